"""``smartrotor aero``: harmonic flap response of the indicial aerodynamic model."""

from __future__ import annotations

import argparse
from typing import Any

from smartrotor.cli._common import add_json_flag, finite_float, require_finite

#: names of the circulatory indicial constant sets, as smartrotor.physics.aero.indicial names
#: them (INDICIAL_SETS; tests/cli/test_aero_cmd.py keeps the two equal); written out here so
#: that `smartrotor --help` does not import the aerodynamics (scipy.signal)
INDICIAL_SETS = ("mach-blended", "compressible", "incompressible", "hariharan-leishman")
MACH_BLENDED = "mach-blended"


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``aero`` subcommand."""
    parser = subparsers.add_parser(
        "aero",
        help="harmonic loads per radian of flap motion (indicial model)",
        description=(
            "Complex c_l (per 0.5 rho V^2 c, up), c_m about the quarter chord and c_h "
            "(per 0.5 rho V^2 c^2; nose up / in the sense of delta) per radian of "
            "delta = Re(delta0 exp(i omega t)), delta trailing edge down."
        ),
    )
    parser.add_argument("--mach", type=finite_float, required=True, help="Mach number (0, 1)")
    parser.add_argument("--reduced-frequency", type=finite_float, required=True,
                        help="k = omega c / (2 V), >= 0")  # fmt: skip
    parser.add_argument("--flap-chord-ratio", type=finite_float, required=True,
                        help="flap chord / chord, in (0, 1)")  # fmt: skip
    parser.add_argument("--indicial", choices=INDICIAL_SETS, default=MACH_BLENDED,
                        help=f"circulatory indicial constants (default {MACH_BLENDED}, the "
                             "model's; docs/aero.md)")  # fmt: skip
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Evaluate the model's transfer function at i omega; complex values as [re, im]."""
    import numpy as np

    from smartrotor.errors import InputError
    from smartrotor.physics.aero.indicial import harmonic_coefficients

    given = (f"--mach {args.mach:g} --reduced-frequency {args.reduced_frequency:g} "
             f"--flap-chord-ratio {args.flap_chord_ratio:g}")
    try:
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            res = harmonic_coefficients(
                args.mach, args.reduced_frequency, args.flap_chord_ratio, args.indicial
            )
    except InputError as exc:   # the model's own names (e.g. the hinge position) with the flags
        raise InputError(f"{given}: {exc}") from exc
    require_finite(res, given)  # --mach 1e-300 or k = 1e308: NaN coefficients, never "valid"
    return {name: [value.real, value.imag] for name, value in res.items()}
