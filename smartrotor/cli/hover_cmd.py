"""``smartrotor hover``: steady hover of the elastic blade (BEMT inflow, elastic twist and flap)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from smartrotor.cli._common import (
    add_json_flag,
    check_tip_mach,
    finite_float,
    path_text,
    rotor_speed,
)
from smartrotor.errors import InputError


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``hover`` subcommand."""
    parser = subparsers.add_parser("hover", help="steady hover: thrust, inflow, tip deflection")
    parser.add_argument("--rotor", required=True, type=path_text,
                        help="froude | mach | path to a rotor YAML file")
    parser.add_argument("--rpm", required=True, type=finite_float, help="rotor speed [rpm], > 0")
    parser.add_argument("--collective-deg", required=True, type=finite_float,
                        help="collective pitch at 0.75R [deg], within +-30")
    parser.add_argument("--environment", choices=("hover", "vacuum"), default="hover",
                        help="ISA sea level (default) or vacuum chamber")
    parser.add_argument("--pressure-mbar", type=finite_float, default=None,
                        help="vacuum-chamber pressure [mbar] (1-5; default 3)")
    parser.add_argument("--compressible", action="store_true", default=None,
                        help="Prandtl-Glauert correction of the lift slope (default: the rotor "
                             "file's analysis.blade_compressibility)")
    parser.add_argument("--no-tip-loss", action="store_true", help="omit Prandtl tip loss")
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Solve the steady hover of a rotor blade."""
    from smartrotor.config import load_rotor
    from smartrotor.physics.aero.hover import MAX_COLLECTIVE, hover_trim
    from smartrotor.physics.environment import atmosphere

    omega = rotor_speed(args.rpm)
    if omega == 0:
        raise InputError("--rpm must be > 0 for hover")
    collective = math.radians(args.collective_deg)
    if abs(collective) > MAX_COLLECTIVE:
        raise InputError(f"--collective-deg must lie within +-30 (got {args.collective_deg:g})")
    pressure = None if args.pressure_mbar is None else args.pressure_mbar * 100.0
    atm = atmosphere(args.environment, pressure)
    rotor = load_rotor(args.rotor)
    check_tip_mach(args.rpm, rotor)
    trim = hover_trim(rotor, omega, collective, atm, tip_loss=not args.no_tip_loss,
                      compressible=args.compressible)
    return {
        "rotor": rotor.name,
        "rpm": args.rpm,
        "collective_deg": args.collective_deg,
        "environment": atm.name,
        "air_density_kg_m3": atm.density,
        "steady_thrust_per_blade_N": trim.thrust_per_blade,
        "thrust_coefficient": trim.thrust_coefficient,
        "inflow_ratio": trim.inflow_ratio,
        "steady_tip_flap_deflection_mm": trim.tip_flap_deflection * 1e3,
        "steady_tip_twist_deg": math.degrees(trim.tip_twist),
        "converged": trim.converged,
    }
