"""Quantities with units at the edges of the package; SI everywhere inside.

Configuration files, run sheets, record headers and the command line may give values in any unit
pint knows (``in``, ``mil``, ``lb``, ``lbf``, ``rpm``, ``deg``, ``g``, ``mbar`` ...) or in the
spellings LabVIEW and spreadsheets write (``Volts``, ``Nm``, ``in-lb``, ``sec``).  They are
converted here, once, to SI values (plain floats or arrays) that the physics uses.  Angles are
stored in radians, rotor speeds in rad/s.

``mil`` means a thousandth of an inch (as in machining and in the paper: "54 mils"); pint's own
``mil`` is an angle, so the token is rewritten to ``thou`` before parsing.

This module also owns the reading of yes/no flags (:func:`yes_no`), which run sheets, tables and
the command line share.  pint is imported on first use (it costs ~0.5 s), and its parsed
definitions are kept in a disk cache between processes (:func:`registry`).
"""

from __future__ import annotations

import math
import os
import re
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from smartrotor.errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    import pint

_MIL = re.compile(r"\bmils?\b")

#: rotor speed: rad/s per rpm
RAD_S_PER_RPM = 2.0 * math.pi / 60.0
#: length: metres per mil (a thousandth of an inch; 1 in = 25.4 mm exactly, as pint's ``thou``)
METRE_PER_MIL = 25.4e-6

#: spellings found in LabVIEW/CSV headers that pint does not parse, mapped to pint names
ALIASES: dict[str, str] = {
    "-": "",
    "1": "",
    "none": "",
    "Volts": "V",
    "volts": "V",
    "Volt": "V",
    "sec": "s",
    "Nm": "N*m",
    "N.m": "N*m",
    "N-m": "N*m",
    "in-lb": "inch*lbf",
    "in.lb": "inch*lbf",
    "in*lb": "inch*lbf",
    "ft-lb": "foot*lbf",
    "Deg": "degree",
    "Degrees": "degree",
    "°": "degree",
    "rad": "radian",
    "Radians": "radian",
    # LabVIEW / DAQmx spellings of channel units (Y_Unit_Label, unit_string)
    "Volt(s)": "V",
    "mVolts": "mV",
    "Newtons": "N",
    "newtons": "N",
    "Newton": "N",
    "Amps": "A",
    "amps": "A",
    "Ohms": "ohm",
    "Seconds": "s",
    "Hertz": "Hz",
    "RPM": "rpm",
    "Pascals": "Pa",
    # temperatures: "Deg C" is degrees Celsius, not an angle
    "Deg C": "degC",
    "deg C": "degC",
    "DegC": "degC",
    "Deg F": "degF",
    "deg F": "degF",
    "DegF": "degF",
    "°C": "degC",
    "°F": "degF",
    "ºC": "degC",
    "Kelvin": "K",
}

#: coherent SI units preferred for the quantities that appear in rotor test records
PREFERRED_SI: tuple[str, ...] = ("V", "N", "N*m", "radian", "s", "Hz", "A", "m")

_TRUE = frozenset({"true", "yes", "1", "y", "t", "on"})
_FALSE = frozenset({"false", "no", "0", "n", "f", "off"})


def rpm_to_rad_s(rpm: float) -> float:
    """Rotor speed [rad/s] from [rpm]."""
    return rpm * RAD_S_PER_RPM


def rad_s_to_rpm(omega: float) -> float:
    """Rotor speed [rpm] from [rad/s]."""
    return omega / RAD_S_PER_RPM


def yes_no(value: Any) -> bool | None:
    """Read a yes/no flag: ``True``/``False``, or None when ``value`` is not one.

    Accepts booleans and the texts ``true/false``, ``yes/no``, ``y/n``, ``t/f``, ``1/0``,
    ``on/off`` in any case, with surrounding blanks.  Callers decide what an unrecognised value
    means (an error naming the field, or "not given").

    Parameters
    ----------
    value : bool, str or None
        The flag as given.
    """
    if isinstance(value, bool):
        return value
    if isinstance(value, (int, np.integer)) and value in (0, 1):
        return bool(value)
    text = str(value if value is not None else "").strip().lower()
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    return None


#: environment variable naming the folder of the unit registry's cache ("off": no cache)
UNIT_CACHE_ENV = "SMARTROTOR_UNIT_CACHE"


def unit_cache_folder() -> Path | None:
    """Folder where pint's parsed unit definitions are kept between processes (None: not kept).

    Building pint's registry parses its definitions file, 0.6-1.3 s on the 2-core reference
    machine, which every process that reads a configuration (each pipeline job, ``smartrotor
    predict``) would pay; from the cache it takes 0.06 s.  The folder is ``$SMARTROTOR_UNIT_CACHE``
    if set (``off`` for none), else ``smartrotor/pint-<version>`` in the user's cache directory.
    """
    import pint
    import platformdirs

    setting = os.environ.get(UNIT_CACHE_ENV, "").strip()
    if setting.lower() in ("off", "0", "no", "false", "none"):
        return None
    base = Path(setting) if setting else platformdirs.user_cache_path("smartrotor",
                                                                      appauthor=False)
    return base / f"pint-{pint.__version__}"


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """Return the package-wide unit registry (created once per process).

    pint's parsed definitions are cached on disk (:func:`unit_cache_folder`).  The cache is an
    optimisation only: if it cannot be written or read (a read-only home on a cluster node, a
    file another process is still writing, a truncated file), the registry is built from the
    definitions, and a cache file that could not be read is removed so that the next process
    writes it again.  The units are pint's either way.
    """
    import pint

    folder = unit_cache_folder()
    if folder is not None:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            return pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=folder)
        except Exception:  # noqa: BLE001 - any failure of the cache means: build without it
            for stale in folder.glob("*.pickle"):
                stale.unlink(missing_ok=True)
    return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


def normalise_unit(unit: str) -> str:
    """Rewrite unit spellings pint reads differently (``mil`` -> ``thou``, ``"-"`` -> ``""``).

    LabVIEW and spreadsheet spellings (:data:`ALIASES`, e.g. ``Volts``, ``Nm``) are mapped to
    pint's names.
    """
    unit = unit.strip()
    if unit in ALIASES:
        return ALIASES[unit]
    return _MIL.sub("thou", unit)


def parse_unit(unit: str) -> pint.Quantity:
    """Parse a unit expression (may carry a factor: ``V/(7.5*mil)``) into a pint quantity.

    Raises
    ------
    InputError
        Naming the offending text if the expression is not a unit.
    """
    import pint

    text = normalise_unit(unit)
    try:
        parsed = registry().parse_expression(text) if text else registry().Quantity(1.0)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, ValueError,
            AttributeError, TypeError, SyntaxError) as exc:
        raise InputError(f"unknown unit {unit!r}") from exc
    if not isinstance(parsed, pint.Quantity):
        parsed = registry().Quantity(float(parsed))
    return parsed


def to_si(value: float, unit: str, si_unit: str) -> float:
    """Convert ``value`` in ``unit`` to the SI unit ``si_unit`` and return a float.

    Parameters
    ----------
    value : float
        Magnitude in ``unit``.
    unit : str
        Unit of ``value`` (any pint expression; ``mil`` is a thousandth of an inch).
    si_unit : str
        Target unit, e.g. ``"m"``, ``"rad/s"``, ``"N*m**2"``; ``""`` for dimensionless.

    Raises
    ------
    InputError
        If the unit is unknown or has the wrong dimension.
    """
    import pint

    source = parse_unit(unit)
    target = parse_unit(si_unit)
    try:
        out = float((value * source / target).to("").magnitude)
    except pint.errors.DimensionalityError as exc:
        want = f"{si_unit!r}" if si_unit else "dimensionless"
        raise InputError(
            f"unit {unit!r} has the wrong dimension (expected something convertible to {want})"
        ) from exc
    # pint takes the radian for a pure number: an angle without its unit would be read in
    # radians (twist 1.0 as 57 deg), a ratio in degrees as radians (20 deg as 0.349), and Hz
    # (cycles per second) as rad/s, 2 pi too small
    have, want = _angle_power(source), _angle_power(target)
    if have != want:
        if want and not have:
            cycles = dict(source.to_root_units().units._units) == {"second": -1}
            hint = ("Hz counts cycles, not radians: give rpm or rad/s" if cycles else
                    f"give the unit (e.g. {si_unit!r}, or in degrees); a bare number is not "
                    "taken as radians")
            raise InputError(f"unit {unit!r} has no angle, but {si_unit!r} has one: {hint}")
        target_text = repr(si_unit) if si_unit else "a pure number"
        raise InputError(f"unit {unit!r} has an angle, but {target_text} has none (a ratio is "
                         "given plain or in %)")
    return out


def _angle_power(quantity) -> int:  # noqa: ANN001 - pint type kept private
    """Return the power of the radian in a pint quantity's root units (deg/s: 1, 1/rad: -1)."""
    return int(round(quantity.to_root_units().units._units.get("radian", 0)))


def from_si(value: float, si_unit: str, unit: str) -> float:
    """Convert an SI value to ``unit`` (inverse of :func:`to_si`)."""
    return to_si(value, si_unit, unit)


def parse_quantity(text: str, si_unit: str) -> float:
    """Parse ``"54 mil"``/``"900 rpm"`` (or a bare number, taken as SI) into an SI float."""
    text = text.strip()
    match = re.fullmatch(r"([-+0-9.eE]+)\s*(.*)", text)
    if not match:
        raise InputError(f"cannot read a quantity from {text!r}")
    try:
        value = float(match.group(1))
    except ValueError as exc:
        raise InputError(f"cannot read a number from {text!r}") from exc
    unit = match.group(2) or si_unit
    return to_si(value, unit, si_unit)


def _unit(unit: str):  # noqa: ANN202 - pint type kept private
    text = normalise_unit(unit) or "dimensionless"
    try:
        return registry().Unit(text)
    except Exception as exc:  # pint raises several error types
        raise InputError(f"unknown unit {unit!r}") from exc


#: pint's names of the units of plane angle (a prefix may stand before them: ``milliradian``)
_ANGLE_UNITS = ("radian", "degree", "arcminute", "arcsecond", "turn", "gradian", "grade")


def is_angle_unit(unit: str) -> bool:
    """Tell whether ``unit`` is a unit of plane angle (``deg``, ``rad``, ``mrad``, ``°``, ...).

    pint treats every dimensionless unit as convertible to radians (``percent``, ``count``, no
    unit at all); a flap angle needs one that *is* an angle.
    """
    if not unit or not str(unit).strip():
        return False
    try:
        parts = dict(_unit(unit)._units)
    except InputError:
        return False
    return len(parts) == 1 and next(iter(parts.values())) == 1 and next(iter(parts)).endswith(
        _ANGLE_UNITS)


def conversion(unit_from: str, unit_to: str) -> tuple[float, float]:
    """Return ``(scale, offset)`` so that ``value_to = scale * value_from + offset``.

    Parameters
    ----------
    unit_from, unit_to : str
        Unit names (pint's, ``mil``, or the spellings of :data:`ALIASES`); affine units such as
        ``degC`` are allowed.

    Raises
    ------
    InputError
        If a unit is unknown or the two are not of the same dimension.
    """
    ureg = registry()
    u_from, u_to = _unit(unit_from), _unit(unit_to)
    try:
        zero = ureg.Quantity(0.0, u_from).to(u_to).magnitude
        one = ureg.Quantity(1.0, u_from).to(u_to).magnitude
    except Exception as exc:
        raise InputError(f"cannot convert {unit_from!r} to {unit_to!r}: {exc}") from exc
    return float(one - zero), float(zero)


def convert(values: np.ndarray | float, unit_from: str, unit_to: str) -> np.ndarray | float:
    """Convert ``values`` (array or float) from ``unit_from`` to ``unit_to``."""
    if unit_from.strip() == unit_to.strip():
        return values
    scale, offset = conversion(unit_from, unit_to)
    return np.asarray(values) * scale + offset if isinstance(values, np.ndarray) else (
        values * scale + offset
    )


def to_coherent_si(values: np.ndarray | float, unit: str) -> tuple[np.ndarray | float, str]:
    """Convert ``values`` in ``unit`` to SI; return ``(values_si, si_unit)``.

    The SI unit is the first of :data:`PREFERRED_SI` with the same dimension (angles go to
    ``radian``); otherwise pint's base units; dimensionless values are returned unchanged with
    the unit ``"dimensionless"``.
    """
    ureg = registry()
    u = _unit(unit)
    if str(u) == "dimensionless":
        return values, "dimensionless"
    for target in PREFERRED_SI:
        t = ureg.Unit(target)
        if t.dimensionality == u.dimensionality:
            return convert(values, unit, target), target
    q = ureg.Quantity(1.0, u).to_base_units()
    return convert(values, unit, f"{q.units}"), f"{q.units}"
