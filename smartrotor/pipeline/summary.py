"""What a run produced, for a person: campaigns and records ok or failed, identified ζ and μ.

:func:`run_summary` reads the pipeline's outputs (each campaign's ``status.json``, its tables and
its ``identified.csv``) -- not Snakemake's log -- so it says the same after a run that did
everything and after one that found nothing to do.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from smartrotor.fileio import csv_number, read_csv
from smartrotor.pipeline.campaigns import Layout, campaign_entry, usable_name

_SYMBOL = {"zeta": "ζ", "mu_no_bearing": "μ (no bearing)", "mu_bearing": "μ (bearing)"}


@dataclass
class CampaignResult:
    """One campaign's outcome.

    Attributes
    ----------
    name : str
    ok : bool
        False for a failed campaign (its campaign.yaml or run sheet does not parse).
    problems : list of str
        Why it failed (every fatal problem), or its warnings.
    records : int
        Run-sheet rows (records) in its tables.
    failed : list of tuple of str
        ``(run_id, first line of the reason)`` of every failed record.
    identified : list of dict
        Rows of its ``identified.csv``.
    synthetic : bool
    """

    name: str
    ok: bool
    problems: list[str] = field(default_factory=list)
    records: int = 0
    failed: list[tuple[str, str]] = field(default_factory=list)
    identified: list[dict[str, Any]] = field(default_factory=list)
    synthetic: bool = False


def _problem_text(p: dict[str, Any]) -> str:
    where = str(p.get("file") or "")
    if p.get("line"):
        where += f" line {p['line']}"
    key = f" [{p['key']}]" if p.get("key") else ""
    return f"{where}{key}: {p.get('message', '')}"


def record_outcomes(layout: Layout, name: str) -> tuple[int, list[tuple[str, str]]]:
    """Count the records of a campaign's tables; list ``(run_id, reason)`` of the failed ones.

    Parameters
    ----------
    layout : Layout
    name : str
        The campaign.
    """
    n = 0
    failed = []
    for table in (layout.test_points(name), layout.ringdowns(name)):
        for row in read_csv(table):
            n += 1
            if (row.get("status") or "ok") != "ok":
                reason = (row.get("error") or row.get("status") or "").strip()
                failed.append((row.get("run_id") or "?", reason.splitlines()[0]
                               if reason else "failed"))
    return n, failed


def campaign_results(layout: Layout, names: list[str]) -> list[CampaignResult]:
    """Read the outcome of each campaign in ``names`` from the processed outputs.

    Parameters
    ----------
    layout : Layout
        Where the outputs are.
    names : list of str
        Campaign folder names (those under ``data/raw``).
    """
    out = []
    for name in names:
        status_path = layout.status(name)
        if not usable_name(name):      # no job, no status file: its problem is its name
            entry = campaign_entry(layout.campaign(name))
            out.append(CampaignResult(name, False, [_problem_text(p.as_dict())
                                                    for p in entry.problems if p.fatal]))
            continue
        if not status_path.is_file():
            out.append(CampaignResult(name, False, ["not processed (the run was interrupted?)"]))
            continue
        status = json.loads(status_path.read_text(encoding="utf8"))
        fatal = [p for p in status.get("problems", []) if p.get("fatal", True)]
        if status.get("status") != "ok":
            out.append(CampaignResult(name, False, [_problem_text(p) for p in fatal],
                                      synthetic=bool(status.get("synthetic"))))
            continue
        res = CampaignResult(name, True, [_problem_text(p) for p in status.get("problems", [])],
                             synthetic=bool(status.get("synthetic")))
        res.records, res.failed = record_outcomes(layout, name)
        res.identified = read_csv(layout.identified(name))
        out.append(res)
    return out


def _value(row: dict[str, Any]) -> str:
    """``0.05011 [0.04983, 0.05038] (method)``, or the status and reason of a row without one."""
    method = (row.get("method") or "").strip()
    how = f" ({method})" if method else ""
    value = csv_number(row, "value")
    status = (row.get("status") or "ok").strip()
    if value is None or status not in ("ok", ""):
        reason = (row.get("reason") or row.get("details") or "").strip().splitlines()
        text = f"{status.replace('_', ' ')}{how}"
        if value is not None:
            text = f"{value:.4g}, {text}"
        return text + (f": {reason[0][:160]}" if reason else "")
    low, high = csv_number(row, "ci_low"), csv_number(row, "ci_high")
    text = f"{value:.4g}"
    if low is not None and high is not None and math.isfinite(low) and math.isfinite(high):
        text += f" [{low:.4g}, {high:.4g}]"
    else:
        text += " (interval not bounded)"
    return text + how


def stale_outputs(layout: Layout, names: list[str]) -> list[Path]:
    """Campaign output folders under ``processed`` whose campaign folder is gone.

    A campaign renamed or removed in ``data/raw`` leaves its outputs of earlier runs; the
    pipeline neither uses nor deletes them (they may be all that is left of a campaign moved
    away by mistake), but the summary names them.  An output folder is one holding a
    ``status.json``.
    """
    processed = Path(layout.processed)
    if not processed.is_dir():
        return []
    known = set(names)
    return sorted(p for p in processed.iterdir()
                  if p.is_dir() and p.name not in known and layout.status(p.name).is_file())


def run_summary(layout: Layout, names: list[str], log: str | None = None) -> tuple[str, bool]:
    """Return the end-of-run summary text, and whether anything failed.

    Parameters
    ----------
    layout : Layout
    names : list of str
        The campaigns of the run.
    log : str, optional
        Path of the run's log, named at the end.

    Returns
    -------
    text : str
    any_failed : bool
        True if a campaign or a record failed (``make run STRICT=1`` exits non-zero then).
    """
    results = campaign_results(layout, names)
    ok = [r for r in results if r.ok]
    n_rec = sum(r.records for r in ok)
    n_bad = sum(len(r.failed) for r in ok)
    lines = [f"campaigns: {len(results)} ({len(ok)} ok, {len(results) - len(ok)} failed); "
             f"records: {n_rec} ({n_rec - n_bad} ok, {n_bad} failed)"]
    for r in results:
        tag = " [synthetic]" if r.synthetic else ""
        if not r.ok:
            lines.append(f"  FAILED campaign {r.name}{tag}:")
            lines += [f"      {p}" for p in r.problems]
            continue
        lines.append(f"  {r.name}{tag}: {r.records - len(r.failed)} of {r.records} records ok")
        for run_id, reason in r.failed:
            lines.append(f"      failed {run_id}: {reason}")
        for row in r.identified:
            name = row.get("parameter") or ""
            if name:
                lines.append(f"      {_SYMBOL.get(name, name)} = {_value(row)}")
            else:
                lines.append(f"      identification: {_value(row)}")
    stale = stale_outputs(layout, names)
    if stale:
        folders = ", ".join(f"{p}/" for p in stale)
        lines.append(f"  outputs of campaigns no longer in {layout.raw}: {folders} (not in the "
                     "report; delete them if the campaign was renamed or removed)")
    if Path(layout.index).is_file():
        lines.append(f"report: {layout.index}")
    else:           # the run stopped before the index was written: say so, never point at none
        lines.append(f"report: not written ({layout.index} is missing; the run stopped before "
                     "it, see the log)")
    if log:
        lines.append(f"log: {log}")
    any_failed = len(ok) < len(results) or n_bad > 0
    return "\n".join(lines), any_failed
