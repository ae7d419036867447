"""``smartrotor predict``: the coupled actuator-flap-rotor response at one test point."""

from __future__ import annotations

import argparse
import warnings
from typing import Any

from smartrotor.cli._common import add_json_flag, finite_float, path_text
from smartrotor.physics import COUPLINGS, ENVIRONMENTS, FLAP_LOADS
from smartrotor.physics.solve import SOLVERS


def _yes_no(text: str) -> bool:
    from smartrotor.units import yes_no

    value = yes_no(text)
    if value is None:
        raise argparse.ArgumentTypeError(f"expected yes or no, got {text!r}")
    return value


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``predict`` subcommand."""
    p = subparsers.add_parser("predict", help="coupled response at one test point")
    p.add_argument("--rotor", required=True, type=path_text,
                   help="froude | mach | path to a rotor YAML file")
    p.add_argument("--rpm", required=True, type=finite_float, help="rotor speed [rpm], >= 0")
    drive = p.add_mutually_exclusive_group(required=True)
    drive.add_argument("--excitation-hz", type=finite_float, help="drive frequency [Hz]")
    drive.add_argument("--harmonic", type=finite_float, help="drive frequency [per rev]")
    p.add_argument("--voltage-rms", type=finite_float, required=True,
                   help="rms of the drive sine [V]")
    p.add_argument("--ac-bias", type=finite_float, default=1.0,
                   help="ac-bias amplification N (default 1 = pure sine)")
    p.add_argument("--collective-deg", type=finite_float, default=0.0,
                   help="collective pitch [deg]")
    p.add_argument("--environment", choices=ENVIRONMENTS, default="hover")
    p.add_argument("--pressure-mbar", type=finite_float, default=None,
                   help="vacuum-chamber pressure [mbar] (1-5; default 3)")
    p.add_argument("--bearing", type=_yes_no, default=None, metavar="yes|no",
                   help="thrust bearing fitted (default: the rotor's)")
    p.add_argument("--mu", type=finite_float, default=None, help="hinge friction coefficient")
    p.add_argument("--zeta", type=finite_float, default=None,
                   help="actuator modal damping ratio")
    p.add_argument("--linkage-mil", type=finite_float, default=None,
                   help="linkage arm [mil]")
    p.add_argument("--coupling", choices=COUPLINGS, default="full")
    p.add_argument("--flap-loads", choices=FLAP_LOADS, default="full")
    p.add_argument("--mass-balanced", action="store_true", help="flap c.g. on the hinge")
    p.add_argument("--solver", choices=SOLVERS, default="fet")
    add_json_flag(p)
    return p


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Predict and return the result mapping."""
    from smartrotor.physics.model import predict

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        result = predict(
            args.rotor, rpm=args.rpm, excitation_hz=args.excitation_hz, harmonic=args.harmonic,
            voltage_rms=args.voltage_rms, ac_bias=args.ac_bias,
            collective_deg=args.collective_deg, environment=args.environment,
            bearing=args.bearing, mu=args.mu, zeta=args.zeta, linkage_mil=args.linkage_mil,
            coupling=args.coupling, flap_loads=args.flap_loads,
            mass_balanced=args.mass_balanced, solver=args.solver,
            pressure_mbar=args.pressure_mbar).to_dict()
    if caught:
        result["warnings"] = sorted({str(w.message) for w in caught})
    return result
