"""Operating points in run-sheet units (smartrotor.physics.condition): what the model refuses.

References: the hover tip Mach number Ω R / a (ISA sea level, a = 340.3 m/s) and the declared
limits of the module (subsonic aerodynamics; drive frequencies up to 10 kHz).
"""

import math

import pytest

from smartrotor.errors import InputError
from smartrotor.physics.condition import MAX_TIP_MACH, operating_point


def test_tip_mach_limit(mach):
    radius = mach.rotor.radius
    rpm_limit = MAX_TIP_MACH * 340.3 / radius * 60 / (2 * math.pi)
    condition, _ = operating_point(mach, 0.99 * rpm_limit, excitation_hz=10)
    assert condition.omega * radius / 340.3 == pytest.approx(0.99 * MAX_TIP_MACH, rel=1e-9)
    with pytest.raises(InputError, match="tip Mach number"):
        operating_point(mach, 1.01 * rpm_limit, excitation_hz=10)


@pytest.mark.parametrize("hz", [0.0, -1.0, 0.1, 0.999, math.inf, math.nan, 1e308, 1.0001e4])
def test_excitation_frequency_out_of_range(mach, hz):
    with pytest.raises(InputError, match="excitation frequency"):
        operating_point(mach, 2000, excitation_hz=hz)


def test_excitation_frequency_from_a_harmonic_is_checked_too(mach):
    with pytest.raises(InputError, match="excitation frequency"):
        operating_point(mach, 2000, harmonic=1e306)


def test_ac_bias_range(mach):
    operating_point(mach, 2000, excitation_hz=10, ac_bias=10)
    for n in (0.5, 10.5, 30, 1e9, math.nan):
        with pytest.raises(InputError, match="ac_bias"):
            operating_point(mach, 2000, excitation_hz=10, ac_bias=n)


@pytest.mark.parametrize("kw, match", [
    (dict(bearing="no"), "bearing must be True or False"),     # "no" is a true string
    (dict(bearing="false"), "bearing must be True or False"),
    (dict(mass_balanced="no"), "mass_balanced must be True or False"),
    (dict(rpm=True), "rpm must be a number"),
    (dict(excitation_hz="10"), "excitation_hz must be a number"),
    (dict(voltage_rms="95"), "voltage_rms must be a number"),
    (dict(mu="0.1"), "mu must be a number"),
    (dict(ac_bias=None), "ac_bias must be a number"),
    (dict(collective_deg=None), "collective_deg must be a number"),
])
def test_values_of_another_type_are_refused_not_taken(mach, kw, match):
    """Found by fuzzing: bearing="no" predicted with the bearing (8.5 deg against 3.9 deg),
    rpm=True ran at 1 rpm, "95" V was converted silently and "4" /rev raised a TypeError."""
    args = dict(rpm=2000, excitation_hz=10, voltage_rms=95.0) | kw
    with pytest.raises(InputError, match=match):
        operating_point(mach, **args)


def test_numpy_numbers_and_bools_are_numbers_and_bools(mach):
    import numpy as np

    c, o = operating_point(mach, np.float64(2000), excitation_hz=np.int64(10),
                           bearing=np.bool_(True), mass_balanced=np.bool_(False))
    assert c.bearing is True and o.mass_balanced is False and c.excitation_hz == 10.0


@pytest.mark.parametrize("rpm", [1e-300, 1e-160, 1e-12, 0.5])
def test_a_rotor_speed_between_rest_and_one_rpm_is_refused(mach, rpm):
    """1e-300 rpm reached the blade aerodynamics as a division by zero (b / V**2), 1e-160 rpm
    as a singular matrix, and below 1e-12 rpm the stability verdict was round-off."""
    with pytest.raises(InputError, match="0 .a rotor at rest. or at least 1"):
        operating_point(mach, rpm, excitation_hz=10)
    assert operating_point(mach, 0, excitation_hz=10)[0].omega == 0
    assert operating_point(mach, 1, excitation_hz=10)[0].omega > 0


def test_a_pressure_is_refused_in_hover(mach):
    """Hover is sea-level standard air: a pressure given with it was ignored without a word."""
    with pytest.raises(InputError, match="only in the vacuum chamber"):
        operating_point(mach, 2000, excitation_hz=10, environment="hover", pressure_mbar=3)
    c, _ = operating_point(mach, 2000, excitation_hz=10, environment="vacuum", pressure_mbar=3)
    assert c.pressure == pytest.approx(300.0)
