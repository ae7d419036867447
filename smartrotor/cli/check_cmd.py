"""``smartrotor check data/raw/<campaign>``: every problem of a campaign folder, nothing run."""

from __future__ import annotations

import argparse
from typing import Any

from smartrotor.cli._common import add_json_flag, path_text


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``check`` subcommand."""
    parser = subparsers.add_parser(
        "check",
        help="validate a campaign folder (campaign.yaml, run sheet, records) without processing",
        description="List every problem of a campaign folder: its name, the campaign.yaml and "
        "run-sheet schemas, the rotor it names, record files (inside the folder, present, "
        "readable), mapped channels, sample rates and time bases, units and calibrations "
        "(monotonic over the ADC range). Exit "
        "status 2 when any problem is found (warnings too, unless --warnings-ok).",
    )
    parser.add_argument("folder", type=path_text, help="campaign folder, e.g. data/raw/my-campaign")
    parser.add_argument("--warnings-ok", action="store_true",
                        help="exit 0 when only warnings are found")
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Check the folder; the result carries ``_exit_status`` 2 when a problem is found."""
    from smartrotor.pipeline.campaigns import campaign_problems

    problems = campaign_problems(args.folder)
    fatal = [p for p in problems if p.fatal]
    failing = fatal if args.warnings_ok else problems
    listing: list[Any] = [p.as_dict() for p in problems] if args.json else \
        [str(p) for p in problems]
    return {"folder": str(args.folder), "problems": listing, "n_fatal": len(fatal),
            "n_warnings": len(problems) - len(fatal), "_exit_status": 2 if failing else 0}
