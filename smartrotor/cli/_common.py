"""Shared helpers of the subcommands: output as text or JSON, numeric argument types.

Imports stay light here and at the top of every ``*_cmd`` module (``smartrotor --help`` builds
every parser); what a subcommand computes with is imported inside its ``run``.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Mapping
from typing import Any

from smartrotor.errors import InputError


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    """Add the ``--json`` flag every subcommand has."""
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")


def _text(obj: Any, indent: int = 0) -> list[str]:
    pad = "  " * indent
    lines: list[str] = []
    if isinstance(obj, Mapping):
        for key, value in obj.items():
            if isinstance(value, Mapping) or (
                isinstance(value, list) and value and isinstance(value[0], Mapping)
            ):
                lines.append(f"{pad}{key}:")
                lines.extend(_text(value, indent + 1))
            else:
                lines.append(f"{pad}{key}: {_fmt(value)}")
    elif isinstance(obj, list):
        for item in obj:
            if isinstance(item, Mapping):
                inner = ", ".join(f"{k}={_fmt(v)}" for k, v in item.items())
                lines.append(f"{pad}- {inner}")
            else:
                lines.append(f"{pad}- {_fmt(item)}")
    else:
        lines.append(f"{pad}{_fmt(obj)}")
    return lines


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return str(value)


def emit(result: Mapping[str, Any], as_json: bool) -> None:
    """Print a result mapping as indented text or as JSON."""
    from smartrotor.fileio import to_plain

    plain = to_plain(result)
    if as_json:
        print(json.dumps(plain, indent=2))
    else:
        print("\n".join(_text(plain)))


def finite_float(text: str) -> float:
    """Parse a finite float for argparse (rejects nan/inf with a clear message)."""
    try:
        value = float(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from exc
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def path_text(text: str) -> str:
    """Parse a file or folder argument for argparse, refusing an empty one (it would be ``.``)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path (give a file or folder name)")
    return text


def rotor_speed(rpm: float) -> float:
    """Rotor speed [rad/s] of an ``--rpm`` value [rpm], rejecting negative speeds.

    As the coupled model (:func:`smartrotor.physics.condition.operating_point`): 0 is a rotor at
    rest, a turning rotor makes at least ``MIN_RPM`` (1e-300 rpm gave a division by zero in
    ``hover`` and per-rev frequencies of 1e302 in ``modes``).
    """
    from smartrotor.physics.condition import MIN_RPM
    from smartrotor.units import rpm_to_rad_s

    if not (math.isfinite(rpm) and rpm >= 0):
        raise InputError(f"--rpm must be >= 0 (got {rpm:g})")
    if 0 < rpm < MIN_RPM:
        raise InputError(f"--rpm must be 0 (a rotor at rest) or at least {MIN_RPM:g} "
                         f"(got {rpm:g})")
    return rpm_to_rad_s(rpm)


def check_tip_mach(rpm: float, rotor: Any) -> None:
    """Refuse an ``--rpm`` whose hover tip Mach number is beyond the model's subsonic range.

    The same limit as ``predict`` (1e308 rpm was an OverflowError traceback in ``modes`` and
    ``hover``).
    """
    from smartrotor.physics.condition import MAX_TIP_MACH
    from smartrotor.physics.environment import SEA_LEVEL_SPEED_OF_SOUND
    from smartrotor.units import rpm_to_rad_s

    tip_mach = rpm_to_rad_s(rpm) * rotor.rotor.radius / SEA_LEVEL_SPEED_OF_SOUND
    if not tip_mach < MAX_TIP_MACH:
        raise InputError(f"--rpm {rpm:g} gives a hover tip Mach number of {tip_mach:.3g} on the "
                         f"{rotor.rotor.radius:.3g} m rotor {rotor.name!r}: the model is "
                         f"subsonic (tip Mach < {MAX_TIP_MACH:g})")


def require_finite(result: Mapping[str, Any], what: str) -> None:
    """Refuse a result holding NaN or infinity (an overflow inside the model) as an error.

    ``what`` names the arguments, e.g. ``"--mach 1e-300"``; the keys that are not finite are
    listed.  A number the model cannot give is never printed as a valid ``None``.
    """
    def bad(value: Any) -> bool:
        if isinstance(value, complex):
            return not (math.isfinite(value.real) and math.isfinite(value.imag))
        if isinstance(value, (list, tuple)):
            return any(bad(v) for v in value)
        try:
            return isinstance(value, (int, float)) and not isinstance(value, bool) and \
                not math.isfinite(value)
        except TypeError:
            return False

    keys = [key for key, value in result.items() if bad(value)]
    if keys:
        raise InputError(f"{what}: the model gives no finite {', '.join(keys)} (an overflow "
                         "at these values: they are beyond what it covers)")
