"""Calibration of raw channels to physical quantities in SI units.

- Per channel: ``gain``/``offset`` (``q = gain·(v − offset)``) or a ``polynomial``
  (``q = Σ c_i v^i``, e.g. the Hall sensor's flap-angle curve), with ``input_unit`` (the raw
  unit the coefficients expect; the file's unit is converted to it first) and ``unit`` (the unit
  of the result, converted to SI afterwards).
- Rotating balance: ``[T, M_flap, Q]ᵀ = K · (v − v₀)`` with a 3×3 matrix ``K`` and offsets
  ``v₀`` applied to the channels ``balance_1…3``; ``units`` are the units of the three results.

A channel without an entry keeps its file unit, converted to SI.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from smartrotor.errors import ConfigError, InputError
from smartrotor.units import convert, is_angle_unit, to_coherent_si

#: SI unit of each calibrated canonical channel
SI_UNITS = {"flap": "radian", "once_per_rev": "V", "drive": "V", "drive_s1": "V",
            "drive_s2": "V", "thrust": "N", "flap_moment": "N*m", "torque": "N*m"}
BALANCE_OUTPUTS = ("thrust", "flap_moment", "torque")


@dataclass(frozen=True)
class Channel:
    """A calibrated channel: samples in SI and the unit name."""

    data: np.ndarray
    unit: str


def apply_channel_calibration(
    values: np.ndarray, file_unit: str, cal: Mapping[str, Any] | None, name: str
) -> Channel:
    """Calibrate one channel and convert it to SI.

    Parameters
    ----------
    values : numpy.ndarray
        Raw samples in ``file_unit``.
    file_unit : str
        Unit written in the file (``""``: taken to be the calibration's ``input_unit``).
    cal : mapping or None
        ``gain``/``offset`` or ``polynomial``, ``input_unit``, ``unit``.
    name : str
        Canonical name (for messages and the SI target).

    Raises
    ------
    ConfigError
        If units are incompatible (naming the channel).
    """
    v = np.asarray(values, dtype=float)
    try:
        if cal:
            in_unit = cal.get("input_unit", file_unit or "")
            if file_unit and in_unit:
                v = np.asarray(convert(v, file_unit, in_unit))
            if "polynomial" in cal:
                q = np.polynomial.polynomial.polyval(v, np.asarray(cal["polynomial"], float))
            else:
                q = float(cal.get("gain", 1.0)) * (v - float(cal.get("offset", 0.0)))
            unit = cal.get("unit", in_unit)
        else:
            q, unit = v, file_unit
        target = SI_UNITS.get(name)
        if target == "radian" and not is_angle_unit(unit):
            # pint converts any dimensionless unit (and none at all) to radians: volts of a
            # Hall sensor without a calibration were read as radians (32 deg for 4.5 deg)
            raise InputError(f"the {name} channel must come out as an angle, but its unit is "
                             f"{unit!r}" + ("" if cal else " and it has no calibration")
                             + "; give a calibration with unit deg or rad")
        if target is None or unit == "":
            data, si = to_coherent_si(q, unit) if unit else (q, "")
        else:
            data, si = np.asarray(convert(q, unit, target)), target
    except InputError as exc:
        raise ConfigError(f"calibration of channel {name!r} (file unit {file_unit!r}): {exc}; "
                          "fix the unit or give it in campaign.yaml 'units'") from exc
    return Channel(np.asarray(data, dtype=float), si)


def monotonic_problem(cal: Mapping[str, Any] | None, lo: float, hi: float) -> str:
    """Why a channel calibration is not strictly monotonic on ``[lo, hi]`` ('' if it is).

    A calibration must map every raw value of the ADC range to one physical value: a
    polynomial whose derivative changes sign inside the range (the Hall-sensor curve
    ``[-20, 7.6, -1.5]`` turns at 2.53 V) or a zero gain would fold two flap angles onto one
    voltage, and the amplitudes computed from it are wrong without any other sign.

    Parameters
    ----------
    cal : mapping or None
        ``polynomial`` or ``gain``/``offset`` (in the calibration's ``input_unit``).
    lo, hi : float
        Range of the raw values [input_unit].
    """
    if not cal:
        return ""
    lo, hi = min(lo, hi), max(lo, hi)
    if "polynomial" in cal:
        coef = np.asarray(cal["polynomial"], dtype=float)
        shown = [float(c) for c in coef]
        deriv = np.polynomial.polynomial.polyder(coef) if coef.size > 1 else np.zeros(1)
        if not np.any(deriv):
            return f"polynomial {shown} is constant"
        roots = np.polynomial.polynomial.polyroots(deriv) if deriv.size > 1 else np.empty(0)
        turning = sorted(float(r.real) for r in np.atleast_1d(roots)
                         if abs(r.imag) < 1e-9 * max(1.0, abs(r.real)) and lo < r.real < hi)
        probe = np.linspace(lo, hi, 2001)
        slope = np.polynomial.polynomial.polyval(probe, deriv)
        if turning and (np.any(slope > 0) and np.any(slope < 0)):
            return (f"polynomial {shown} is not monotonic over the ADC range "
                    f"[{lo:g}, {hi:g}]: its slope changes sign at {turning[0]:.4g}")
        return ""
    if float(cal.get("gain", 1.0)) == 0.0:
        return "gain is zero"
    return ""


def apply_balance(
    inputs: Mapping[str, np.ndarray], file_units: Mapping[str, str], cal: Mapping[str, Any]
) -> dict[str, Channel]:
    """Apply the 3×3 balance matrix: thrust [N], flap moment [N·m], torque [N·m].

    Raises
    ------
    ConfigError
        If the matrix is singular-shaped or units are incompatible.
    """
    names = list(cal.get("inputs", ["balance_1", "balance_2", "balance_3"]))
    in_unit = cal.get("input_unit", "")
    rows = []
    for n in names:
        v = np.asarray(inputs[n], dtype=float)
        fu = file_units.get(n, "")
        if fu and in_unit:
            try:
                v = np.asarray(convert(v, fu, in_unit))
            except InputError as exc:
                raise ConfigError(f"balance calibration, channel {n!r}: {exc}") from exc
        rows.append(v)
    v = np.vstack(rows)
    k = np.asarray(cal["matrix"], dtype=float)
    if k.shape != (3, 3):
        raise ConfigError(f"balance calibration: matrix must be 3x3, got {k.shape}")
    if np.linalg.matrix_rank(k) < 3:
        raise ConfigError("balance calibration: matrix is singular (two loads not told apart)")
    v0 = np.asarray(cal.get("offsets", [0.0, 0.0, 0.0]), dtype=float)[:, None]
    q = k @ (v - v0)
    units = list(cal.get("units", ["N", "N*m", "N*m"]))
    out = {}
    for i, name in enumerate(BALANCE_OUTPUTS):
        try:
            out[name] = Channel(np.asarray(convert(q[i], units[i], SI_UNITS[name])),
                                SI_UNITS[name])
        except InputError as exc:
            raise ConfigError(f"balance calibration, output {name!r}: {exc}") from exc
    return out


def calibrate(
    raw: Mapping[str, np.ndarray], file_units: Mapping[str, str], calibration: Mapping[str, Any]
) -> dict[str, Channel]:
    """Calibrate canonical raw channels (after the channel map) into SI physical channels."""
    out: dict[str, Channel] = {}
    balance_in = {k: raw[k] for k in ("balance_1", "balance_2", "balance_3") if k in raw}
    if balance_in:
        missing = [k for k in ("balance_1", "balance_2", "balance_3") if k not in balance_in]
        if missing:
            raise ConfigError(
                f"the rotating balance needs all three bridges: {', '.join(missing)} not in the "
                f"record (have {', '.join(sorted(balance_in))}; check campaign.yaml 'channels' "
                "and the record's channel names)")
        if "balance" not in calibration:
            raise ConfigError("balance channels are mapped but campaign.yaml 'calibration' has "
                              "no 'balance' entry (the 3x3 matrix)")
        out.update(apply_balance(balance_in, file_units, calibration["balance"]))
    for name, values in raw.items():
        if name.startswith("balance_"):
            continue
        out[name] = apply_channel_calibration(values, file_units.get(name, ""),
                                              calibration.get(name), name)
    return out
