"""``smartrotor modes``: rotating natural frequencies of the blade (flap and torsion).

Blade flap and torsion frequencies in per-rev and Hz, and the actuator (bender-flap) frequencies
in Hz: bender with the flap inertia, centrifugal stiffening and the propeller hinge stiffness, no
air loads.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from smartrotor.cli._common import (
    add_json_flag,
    check_tip_mach,
    finite_float,
    path_text,
    rotor_speed,
)
from smartrotor.errors import InputError

#: the most blade elements taken, as ``analysis.n_blade_elements`` in a rotor file (1e8 asked
#: for a 1 EiB matrix: a MemoryError traceback)
MAX_ELEMENTS = 200

if TYPE_CHECKING:  # pragma: no cover
    from smartrotor.config import Rotor


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``modes`` subcommand."""
    parser = subparsers.add_parser("modes", help="natural frequencies: blade, actuator")
    parser.add_argument("--rotor", required=True, type=path_text,
                        help="froude | mach | path to a rotor YAML file")
    parser.add_argument("--rpm", required=True, type=finite_float, help="rotor speed [rpm], >= 0")
    parser.add_argument("--elements", type=int, default=None,
                        help="blade elements (default: analysis.n_blade_elements; at most "
                        f"{MAX_ELEMENTS})")
    add_json_flag(parser)
    return parser


def blade_frequencies(rotor: Rotor, omega: float, n_elements: int | None = None
                      ) -> dict[str, Any]:
    """Blade flap and torsion frequencies in per-rev (None at 0 rpm) and Hz, lowest first."""
    from smartrotor.physics.structure.blade import blade_model, blade_modes

    modes = blade_modes(blade_model(rotor, omega, n_elements), rotor.analysis.n_flap_modes,
                        rotor.analysis.n_torsion_modes)
    flap, tors = modes.of_kind("flap"), modes.of_kind("torsion")
    return {
        "blade_flap_per_rev": modes.per_rev[flap],
        "blade_torsion_per_rev": modes.per_rev[tors],
        "blade_flap_hz": modes.hz[flap],
        "blade_torsion_hz": modes.hz[tors],
    }


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Compute the blade modes of a rotor at one speed."""
    from smartrotor.config import load_rotor
    from smartrotor.physics.coupled import actuator_modes

    omega = rotor_speed(args.rpm)
    if args.elements is not None and args.elements > MAX_ELEMENTS:
        raise InputError(f"--elements must be at most {MAX_ELEMENTS} (got {args.elements})")
    rotor = load_rotor(args.rotor)
    check_tip_mach(args.rpm, rotor)
    result: dict[str, Any] = {"rotor": rotor.name, "rpm": args.rpm}
    result.update(blade_frequencies(rotor, omega, args.elements))
    result["actuator_hz"] = actuator_modes(rotor, omega)[2].frequency_hz
    return result
