"""``smartrotor identify CAMPAIGN``: ζ and μ of one campaign, with their 95 % intervals.

Reads the campaign's processed tables (``test_points.csv``, ``ringdowns.csv`` and the calibrated
ring-down records) from ``--processed`` (default: ``data/processed/<campaign>`` beside the
campaign's ``data/raw``); if they are not there, the campaign's records are ingested into it
first, and if they are older than the run sheet, ``campaign.yaml`` or a record, it refuses
(they would not be this campaign's data).  Writes ``identified.csv`` and
``identification_points.csv`` to ``--out`` (default: ``identify-cli/`` in the processed folder —
never over the pipeline's own ``identified.csv``, which a later ``make run`` would not redo) and
prints the identified parameters; ``--write-rotor FILE`` writes a rotor file with the identified
values.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
from pathlib import Path
from typing import Any

from smartrotor.cli._common import add_json_flag, finite_float, path_text
from smartrotor.errors import ConfigError, InputError


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``identify`` subcommand."""
    p = subparsers.add_parser(
        "identify", help="identify zeta and mu of a campaign (95 %% intervals)",
        description="Identify the actuator damping ratio zeta (bench and loaded ring-downs) and "
        "the hinge friction coefficient mu (forced responses by the coupled model, loaded "
        "ring-downs by the viscous + Coulomb decay) of one campaign folder.")
    p.add_argument("campaign", type=path_text, help="campaign folder (data/raw/<campaign>)")
    p.add_argument("--processed", default=None, type=path_text,
                   help="folder of the campaign's processed tables (default: "
                   "data/processed/<campaign> beside data/raw); ingested first if empty")
    p.add_argument("--out", default=None, metavar="DIR", type=path_text,
                   help="folder for identified.csv and identification_points.csv (default: "
                   "identify-cli/ in the processed folder)")
    p.add_argument("--write-rotor", default=None, metavar="FILE", type=path_text,
                   help="write a rotor YAML file with the identified values "
                   "(source: identified)")
    p.add_argument("--threshold", type=finite_float, default=None,
                   help="|d ln A / d ln mu| below which a test point is left out "
                   "(default 0.02), >= 0")
    p.add_argument("--points", action="store_true",
                   help="also print the per-point table (sensitivities, exclusions)")
    add_json_flag(p)
    return p


def _stale(campaign: Path, processed: Path) -> str | None:
    """Why the processed tables do not describe the campaign as it is now (None if they do).

    The control files must be older than ``test_points.csv``; the run sheet's rows must be the
    tables' rows; every record must exist and hold the bytes its summary
    (``records/<run_id>.json``) was made from (SHA-256: a record replaced by an older file, or
    removed, is found too).
    """
    import json

    from smartrotor.fileio import read_csv, sha256_of
    from smartrotor.records.campaign import CAMPAIGN_FILE, RUNSHEET_FILE, list_runs

    made = (processed / "test_points.csv").stat().st_mtime
    for f in (campaign / CAMPAIGN_FILE, campaign / RUNSHEET_FILE):
        if f.is_file() and f.stat().st_mtime > made:
            return f"{f} is newer than the tables"
    runs = list_runs(campaign)
    tables = {str(r.get("run_id")) for name in ("test_points.csv", "ringdowns.csv")
              if (processed / name).is_file() for r in read_csv(processed / name)}
    if set(runs) != tables:
        parts = []
        if tables - set(runs):
            parts.append(f"not in the run sheet: {', '.join(sorted(tables - set(runs)))}")
        if set(runs) - tables:
            parts.append(f"not in the tables: {', '.join(sorted(set(runs) - tables))}")
        return f"the tables' rows are not the run sheet's ({'; '.join(parts)})"
    for run_id, row in runs.items():
        record = campaign / str(row.get("file") or "")
        summary = processed / "records" / f"{run_id}.json"
        if not record.is_file():
            return f"the record of {run_id} ({record}) is not there"
        try:
            made_from = json.loads(summary.read_text(encoding="utf8")).get("raw_sha256")
        except (OSError, ValueError):
            return f"{summary} is missing or unreadable"
        if made_from and made_from != sha256_of(record):
            return f"{record} is not the file the tables were made from (another SHA-256)"
    return None


def _processed_dir(campaign: Path, given: str | None) -> Path:
    if given:
        return Path(given)
    raw = campaign.resolve()
    if raw.parent.name == "raw":
        return raw.parent.parent / "processed" / raw.name
    return raw.parent / "processed" / raw.name


def _ingest(campaign: Path, processed: Path) -> None:
    from smartrotor.pipeline.ingest import aggregate_campaign, process_run
    from smartrotor.records.campaign import read_runsheet

    records = processed / "records"
    for row in read_runsheet(campaign):
        rid = row["run_id"]
        process_run(campaign, rid, records / f"{rid}.h5", records / f"{rid}.json", row=row)
    aggregate_campaign(campaign, records, processed / "test_points.csv",
                       processed / "ringdowns.csv")


def _writable_folder(path: Path, flag: str) -> None:
    """Make ``path`` (a folder the command writes into), or say in one line why it cannot be.

    A file there, or a parent that cannot be made or written, was a FileExistsError /
    NotADirectoryError traceback after the identification had run.
    """
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{flag} {path}: is a file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{flag} {path}: cannot make the folder "
                          f"({exc.strerror or exc})") from exc
    if not os.access(path, os.W_OK | os.X_OK):
        raise ConfigError(f"{flag} {path}: the folder is not writable")


def _number(value: Any) -> float | None:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Identify the campaign; return the parameters (and the points with ``--points``)."""
    from smartrotor.fileio import read_csv
    from smartrotor.pipeline import identify as ident
    from smartrotor.pipeline.campaigns import rotor_file
    from smartrotor.records.campaign import CAMPAIGN_FILE, load_campaign

    folder = Path(args.campaign)
    if not folder.is_dir():
        raise ConfigError(f"{folder}: not a folder (give data/raw/<campaign>)")
    if not (folder / CAMPAIGN_FILE).is_file():
        raise ConfigError(f"{folder}: not a campaign folder (no {CAMPAIGN_FILE})")
    if args.threshold is not None and args.threshold < 0:
        raise InputError(f"--threshold must be >= 0 (a |d ln A / d ln mu|; got "
                         f"{args.threshold:g})")
    if args.write_rotor and Path(args.write_rotor).is_dir():
        raise ConfigError(f"--write-rotor {args.write_rotor}: is a folder; give a file name")
    camp = load_campaign(folder)
    processed = _processed_dir(folder, args.processed)
    out_dir = Path(args.out) if args.out else processed / "identify-cli"
    if args.out:                # before the ingest and the identification, not after them
        _writable_folder(out_dir, "--out")
    ingested = False
    if not ((processed / "test_points.csv").is_file() and
            (processed / "ringdowns.csv").is_file()):
        _writable_folder(processed, "--processed")
        _writable_folder(processed / "records", "--processed")
        _ingest(folder, processed)
        ingested = True
    else:
        stale = _stale(folder, processed)
        if stale:
            raise ConfigError(f"{processed}: the processed tables are stale: {stale}; run "
                              "`make run` first, or give --processed an empty folder")
    _writable_folder(out_dir, "--out")
    kw = {} if args.threshold is None else {"threshold": args.threshold}
    rows = ident.identify_campaign(folder, processed, out_dir=out_dir, **kw)
    out: dict[str, Any] = {
        "campaign": folder.name,
        "processed": str(processed),
        "ingested": ingested,
        "identified_csv": str(out_dir / ident.IDENTIFIED_FILE),
        "points_csv": str(out_dir / ident.POINTS_FILE),
        "parameters": [
            {"parameter": r["parameter"], "value": _number(r["value"]),
             "ci_low": _number(r["ci_low"]), "ci_high": _number(r["ci_high"]),
             "method": r["method"], "n": r["n"], "status": r["status"],
             "identifiable": bool(r["identifiable"]),
             **({"reason": r["reason"]} if r["reason"] else {})}
            for r in rows],
    }
    if args.points:
        keep = ("run_id", "kind", "parameter", "used", "exclusion", "dlnA_dlnmu",
                "residual_pct", "zeta_decay", "mu")
        out["points"] = [{k: p.get(k) for k in keep if p.get(k) not in (None, "")}
                         for p in read_csv(out_dir / ident.POINTS_FILE)]
    if args.write_rotor:
        try:
            path = ident.write_identified_rotor(rotor_file(camp), rows, args.write_rotor,
                                                folder.name, _dt.date.today())
        except InputError as exc:
            out["rotor_file"] = None
            out["rotor_file_error"] = str(exc)
        except OSError as exc:
            raise ConfigError(f"--write-rotor {args.write_rotor}: cannot write it "
                              f"({exc.strerror or exc})") from exc
        else:
            out["rotor_file"] = str(path)
    return out
