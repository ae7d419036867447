"""``smartrotor config show``: every parameter of a rotor configuration with unit and source."""

from __future__ import annotations

import argparse
import json
from typing import Any

from smartrotor.cli._common import add_json_flag, path_text


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``config`` subcommand."""
    parser = subparsers.add_parser("config", help="show or check a rotor configuration")
    actions = parser.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True
    show = actions.add_parser("show", help="print every parameter: value (SI), unit, source")
    show.add_argument("--rotor", required=True, type=path_text,
                      help="froude | mach | path to a rotor YAML file")
    add_json_flag(show)
    schema = actions.add_parser("schema", help="print the JSON schema of a rotor file")
    add_json_flag(schema)
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Run ``config show`` or ``config schema``."""
    from smartrotor.config import load_rotor, parameter_table, rotor_json_schema

    if args.action == "schema":
        args.json = True
        return rotor_json_schema()
    rotor = load_rotor(args.rotor)
    if args.json:
        return parameter_table(rotor)
    lines = {}
    for key, p in rotor.provenance.items():
        unit = f" {p.unit}" if p.unit else ""
        given = ""
        if p.given_unit and p.given_unit != p.unit:
            given = f" (given {p.given} {p.given_unit})"
        value = json.dumps(p.value) if isinstance(p.value, (bool, str)) else f"{p.value:.6g}"
        lines[key] = f"{value}{unit}{given}  [{p.source}] {p.note}"
    return {"rotor": rotor.name, "file": rotor.source_file, "parameters": len(lines), **lines}
