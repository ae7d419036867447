"""Quantities with units at the edges of the package; SI everywhere inside.

Configuration files, run sheets and the command line may give values in any unit pint knows
(``in``, ``mil``, ``lb``, ``lbf``, ``rpm``, ``deg``, ``g``, ``mbar`` ...).  They are converted here,
once, to SI values (plain floats) that the physics uses.  Angles are stored in radians, rotor speeds
in rad/s.

``mil`` means a thousandth of an inch (as in machining and in the paper: "54 mils"); pint's own
``mil`` is an angle, so the token is rewritten to ``thou`` before parsing.
"""

from __future__ import annotations

import re
from functools import lru_cache

import pint

from smartrotor.errors import InputError

_MIL = re.compile(r"\bmils?\b")


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """Return the package-wide unit registry (created once)."""
    return pint.UnitRegistry(autoconvert_offset_to_baseunit=True)


def normalise_unit(unit: str) -> str:
    """Rewrite unit spellings pint reads differently (``mil`` -> ``thou``, ``"-"`` -> ``""``)."""
    unit = unit.strip()
    if unit in {"-", "1", "none"}:
        return ""
    return _MIL.sub("thou", unit)


def parse_unit(unit: str) -> pint.Quantity:
    """Parse a unit expression (may carry a factor: ``V/(7.5*mil)``) into a pint quantity.

    Raises
    ------
    InputError
        Naming the offending text if the expression is not a unit.
    """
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
    source = parse_unit(unit)
    target = parse_unit(si_unit)
    try:
        return float((value * source / target).to("").magnitude)
    except pint.errors.DimensionalityError as exc:
        want = f"{si_unit!r}" if si_unit else "dimensionless"
        raise InputError(
            f"unit {unit!r} has the wrong dimension (expected something convertible to {want})"
        ) from exc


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
