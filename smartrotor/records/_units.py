"""Unit conversion of raw-record quantities to SI.

Built on the package-wide registry of :mod:`smartrotor.units` (so ``mil`` is a thousandth of an
inch here too), plus the unit spellings found in LabVIEW and CSV headers.  The registry is loaded
lazily: pint costs ~0.2 s to import and the workflow imports this module per job.
"""

from __future__ import annotations

import numpy as np

from smartrotor.errors import InputError

#: spellings found in LabVIEW/CSV headers that pint does not parse, mapped to pint names
_ALIASES: dict[str, str] = {
    "": "dimensionless",
    "-": "dimensionless",
    "1": "dimensionless",
    "Volts": "V",
    "volts": "V",
    "Volt": "V",
    "sec": "s",
    "Nm": "N*m",
    "N.m": "N*m",
    "N-m": "N*m",
    "lbf": "lbf",
    "in-lb": "inch*lbf",
    "in.lb": "inch*lbf",
    "in*lb": "inch*lbf",
    "ft-lb": "foot*lbf",
    "deg": "degree",
    "Deg": "degree",
    "rad": "radian",
}


def _registry():  # noqa: ANN202 - pint type kept private
    from smartrotor.units import registry

    return registry()


def _parse(unit: str):  # noqa: ANN202
    from smartrotor.units import normalise_unit

    text = _ALIASES.get(unit.strip(), normalise_unit(unit) or "dimensionless")
    try:
        return _registry().Unit(text)
    except Exception as exc:  # pint raises several error types
        raise InputError(f"unknown unit {unit!r}") from exc


def conversion(unit_from: str, unit_to: str) -> tuple[float, float]:
    """Return ``(scale, offset)`` so that ``value_to = scale * value_from + offset``.

    Parameters
    ----------
    unit_from, unit_to : str
        Unit strings understood by pint (plus a few LabVIEW spellings such as ``Volts``, ``Nm``).

    Raises
    ------
    InputError
        If a unit is unknown or the two are not of the same dimension.
    """
    ureg = _registry()
    u_from, u_to = _parse(unit_from), _parse(unit_to)
    try:
        zero = ureg.Quantity(0.0, u_from).to(u_to).magnitude
        one = ureg.Quantity(1.0, u_from).to(u_to).magnitude
    except Exception as exc:
        raise InputError(f"cannot convert {unit_from!r} to {unit_to!r}: {exc}") from exc
    return float(one - zero), float(zero)


def convert(values: np.ndarray | float, unit_from: str, unit_to: str) -> np.ndarray | float:
    """Convert ``values`` from ``unit_from`` to ``unit_to`` (affine units allowed)."""
    if unit_from.strip() == unit_to.strip():
        return values
    scale, offset = conversion(unit_from, unit_to)
    return np.asarray(values) * scale + offset if isinstance(values, np.ndarray) else (
        values * scale + offset
    )


#: coherent SI units preferred for the quantities that appear in rotor test records
PREFERRED_SI: tuple[str, ...] = ("V", "N", "N*m", "radian", "s", "Hz", "A", "m", "dimensionless")


def to_si(values: np.ndarray | float, unit: str) -> tuple[np.ndarray | float, str]:
    """Convert ``values`` in ``unit`` to SI; return ``(values_si, si_unit)``.

    The SI unit is the first of :data:`PREFERRED_SI` with the same dimension (angles go to
    ``radian``); otherwise pint's base units.
    """
    ureg = _registry()
    u = _parse(unit)
    if str(u) == "dimensionless":
        return values, "dimensionless"
    for target in PREFERRED_SI:
        t = ureg.Unit(target)
        if t.dimensionality == u.dimensionality:
            return convert(values, unit, target), target
    q = ureg.Quantity(1.0, u).to_base_units()
    return convert(values, unit, f"{q.units}"), f"{q.units}"
