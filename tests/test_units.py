"""Unit conversion at the edges (reference: exact definitions of the units, NIST SP 811)."""

import math

import numpy as np
import pytest

from smartrotor.errors import InputError
from smartrotor.units import normalise_unit, parse_quantity, to_si


@pytest.mark.parametrize(
    ("value", "unit", "si", "expected"),
    [
        (54, "mil", "m", 54 * 25.4e-6),            # 1 mil = 0.001 in = 25.4 um exactly
        (3.0, "ft", "m", 0.9144),                  # 1 ft = 0.3048 m exactly
        (900, "rpm", "rad/s", 900 * 2 * math.pi / 60),
        (6, "deg", "rad", math.radians(6)),
        (6, "lbf", "N", 6 * 4.4482216152605),      # 1 lbf = 4.4482216152605 N exactly
        (3.75, "g", "kg", 3.75e-3),
        (-274, "pm/V", "m/V", -274e-12),
        (140 / 7.5, "V/mil", "V/m", 140 / (7.5 * 25.4e-6)),
        (3, "mbar", "Pa", 300.0),
        (1.0, "lbf*in**2", "N*m**2", 4.4482216152605 * 0.0254**2),
        (0.2, "", "", 0.2),
    ],
)
def test_to_si_exact_definitions(value, unit, si, expected):
    assert to_si(value, unit, si) == pytest.approx(expected, rel=1e-12)


def test_mils_is_a_length_not_an_angle():
    # pint's own "mil" is an angle; the package reads it as a thousandth of an inch
    assert normalise_unit("mils") == "thou"
    assert to_si(1, "mils", "m") == pytest.approx(25.4e-6)


def test_wrong_dimension_is_named():
    with pytest.raises(InputError, match="wrong dimension"):
        to_si(1.0, "kg", "m")


def test_unknown_unit_is_named():
    with pytest.raises(InputError, match="unknown unit 'furlongz'"):
        to_si(1.0, "furlongz", "m")


def test_parse_quantity_with_and_without_unit():
    assert parse_quantity("54 mil", "m") == pytest.approx(1.3716e-3)
    assert parse_quantity("0.002", "m") == 0.002
    with pytest.raises(InputError):
        parse_quantity("fast", "m")


@pytest.fixture
def fresh_registry(monkeypatch, tmp_path):
    """The unit registry rebuilt with its disk cache in ``tmp_path`` (and restored after)."""
    from smartrotor import units

    monkeypatch.setenv(units.UNIT_CACHE_ENV, str(tmp_path))
    units.registry.cache_clear()
    yield tmp_path
    units.registry.cache_clear()


CASES = [(54, "mil", "m"), (900, "rpm", "rad/s"), (6, "lbf*in", "N*m"), (-274, "pm/V", "m/V")]


def test_unit_cache_gives_the_units_of_a_registry_built_without_it(fresh_registry):
    # reference: the exact definitions in test_to_si_exact_definitions, through the registry
    # first built (writing the cache) and then read back from it
    from smartrotor import units

    written = [to_si(*case) for case in CASES]
    assert list(fresh_registry.glob("pint-*/*.pickle"))       # the cache was written
    units.registry.cache_clear()
    assert [to_si(*case) for case in CASES] == written
    assert written[0] == pytest.approx(54 * 25.4e-6, rel=1e-12)


def test_unreadable_unit_cache_falls_back_and_is_rewritten(fresh_registry):
    # a truncated cache file (a process killed while writing it) must not break unit parsing
    from smartrotor import units

    to_si(1.0, "in", "m")
    for cached in fresh_registry.glob("pint-*/*.pickle"):
        cached.write_bytes(cached.read_bytes()[:20])
    units.registry.cache_clear()
    assert to_si(1.0, "in", "m") == pytest.approx(0.0254, rel=1e-12)
    units.registry.cache_clear()                  # the next process writes it again
    assert to_si(2.0, "in", "m") == pytest.approx(0.0508, rel=1e-12)
    assert all(p.stat().st_size > 20 for p in fresh_registry.glob("pint-*/*.pickle"))


def test_unit_cache_can_be_switched_off(fresh_registry, monkeypatch):
    from smartrotor import units

    monkeypatch.setenv(units.UNIT_CACHE_ENV, "off")
    units.registry.cache_clear()
    assert units.unit_cache_folder() is None
    assert to_si(1.0, "ft", "m") == pytest.approx(0.3048, rel=1e-12)


@pytest.mark.parametrize("value, unit, si_unit, match", [
    (1.0, "", "rad", "bare number is not taken as radians"),    # twist 1.0 read as 57 deg
    (20.0, "deg", "", "has an angle"),                          # a ratio in degrees
    (15.0, "Hz", "rad/s", "Hz counts cycles"),                  # 2 pi too small
    (5.73, "", "1/rad", "bare number"),
])
def test_an_angle_is_never_taken_for_a_pure_number(value, unit, si_unit, match):
    """pint takes the radian as dimensionless; a rotor file must say which angle it means.
    Reference: the units' definitions (deg = pi/180 rad, rpm = 2 pi rad/min)."""
    from smartrotor.errors import InputError
    from smartrotor.units import to_si

    with pytest.raises(InputError, match=match):
        to_si(value, unit, si_unit)


@pytest.mark.parametrize("value, unit, si_unit, expected", [
    (1.0, "deg", "rad", np.pi / 180), (900.0, "rpm", "rad/s", 30 * np.pi),
    (0.1, "1/deg", "1/rad", 18 / np.pi), (20.0, "percent", "", 0.2),
    (2.0, "turn", "rad", 4 * np.pi)])
def test_angles_convert_with_their_units(value, unit, si_unit, expected):
    from smartrotor.units import to_si

    assert to_si(value, unit, si_unit) == pytest.approx(expected, rel=1e-12)
