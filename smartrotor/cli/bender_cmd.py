"""``smartrotor bender``: static force-stroke and first mode of a rotor's piezo bender."""

from __future__ import annotations

import argparse
import math
from typing import Any

from smartrotor.cli._common import add_json_flag, finite_float, path_text, require_finite
from smartrotor.errors import InputError


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``bender`` subcommand."""
    parser = subparsers.add_parser(
        "bender", help="bender free stroke, block force, static flap amplitude, first mode",
        description="Static performance of the rotor's piezo bender at a drive (amplitudes are "
                    "+- half peak-to-peak); refuses a drive that would depole a sheet.")
    parser.add_argument("--rotor", required=True, type=path_text,
                        help="froude | mach | path to a rotor YAML file")
    parser.add_argument("--voltage-rms", type=finite_float, default=None,
                        help="rms of the input sine S [V] (default: drive.rated_voltage_rms)")
    parser.add_argument("--ac-bias", type=finite_float, default=None,
                        help="ac-bias amplification N, 1 = pure sine, at most 10 (default: "
                        "drive.ac_bias)")
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Compute the bender figures."""
    import numpy as np

    from smartrotor.config import load_rotor
    from smartrotor.physics.condition import MAX_AC_BIAS
    from smartrotor.physics.structure.bender import bender_model, bender_modes, static_performance
    from smartrotor.units import METRE_PER_MIL

    rotor = load_rotor(args.rotor)
    v = rotor.drive.rated_voltage_rms if args.voltage_rms is None else args.voltage_rms
    n = rotor.drive.ac_bias if args.ac_bias is None else args.ac_bias
    if v < 0:
        raise InputError(f"--voltage-rms must be >= 0 (got {v:g})")
    if not 1 <= n <= MAX_AC_BIAS:
        # as predict's: ac bias 100 gave a static flap amplitude of 469 deg as a valid number
        raise InputError(f"--ac-bias must be in [1, {MAX_AC_BIAS:g}] (1 = pure sine; got {n:g})")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        perf = static_performance(rotor, v, n)
    modes = bender_modes(bender_model(rotor, 0.0, flap_inertia=True), 1)
    out = {
        "rotor": rotor.name,
        "voltage_rms_V": v,
        "ac_bias": n,
        "linkage_arm_mil": rotor.bender.linkage_arm / METRE_PER_MIL,
        "free_tip_deflection_mil": perf.free_tip_deflection / METRE_PER_MIL,
        "block_force_N": perf.block_force,
        "tip_stiffness_N_per_m": perf.tip_stiffness,
        "flap_static_amplitude_deg": math.degrees(perf.flap_static_amplitude),
        "first_mode_hz": float(modes.frequency_hz[0]),
        "peak_field_against_polarization_V_per_m": perf.peak_field_against_polarization,
        "peak_field_against_polarization_V_per_mil":
            perf.peak_field_against_polarization * METRE_PER_MIL,
        "depoling_field_V_per_mil": perf.depoling_field * METRE_PER_MIL,
    }
    require_finite(out, f"--voltage-rms {v:g} --ac-bias {n:g}")
    return out
