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
