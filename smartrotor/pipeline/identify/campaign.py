"""One campaign's identification, the gathered table and the identified rotor.

:func:`identify_campaign` writes ``identified.csv`` and ``identification_points.csv`` in the
campaign's processed folder from its measurements only; :func:`gather_identified` joins the
campaigns' tables into ``identified_parameters.csv``; :func:`identified_rotor` gives the rotor
configuration with the identified values (``source: identified``).
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from scipy import special

from smartrotor.config import load_rotor
from smartrotor.errors import ConfigError, InputError, SmartrotorError
from smartrotor.fileio import atomic_write_text, read_csv, write_csv
from smartrotor.pipeline.campaigns import rotor_file, rotor_problems
from smartrotor.pipeline.identified import MODEL_KEYS, identified_values
from smartrotor.pipeline.identify.forced import MU_RANGE, SENSITIVITY_THRESHOLD, MuFit, fit_groups
from smartrotor.pipeline.identify.loaded import identify_loaded_ringdowns
from smartrotor.pipeline.identify.ringdown import identify_zeta
from smartrotor.pipeline.identify.tables import (
    COLUMNS,
    CONFIDENCE,
    IDENTIFIED_FILE,
    METHODS,
    POINT_COLUMNS,
    POINTS_FILE,
    point_row,
)
from smartrotor.records.campaign import load_campaign
from smartrotor.yamlload import safe_loader


def _mu_point_rows(campaign: str, fits: Sequence[MuFit]) -> list[dict]:
    out = []
    for f in fits:
        for p in f.points:
            amp = p.model_amplitude
            out.append(point_row(
                campaign, p.row, "response", parameter=f.parameter, bearing=p.bearing,
                used=not p.exclusion and math.isfinite(f.value), exclusion=p.exclusion,
                measured_amplitude_deg=math.degrees(p.measured) if math.isfinite(p.measured)
                else None,
                model_amplitude_deg=math.degrees(amp) if math.isfinite(amp) else None,
                residual_pct=100 * (amp / p.measured - 1) if math.isfinite(amp)
                and math.isfinite(p.measured) else None,
                dlnA_dlnmu=p.sensitivity, dlnA_dlnzeta=p.sensitivity_zeta,
                time_elements=p.response.fine_elements if p.response else None))
    return out


def failed_row(campaign: str, parameter: str, method: str, exc: Exception) -> dict[str, Any]:
    """Return the ``identified.csv`` row of an identification that could not run (``exc``)."""
    return {"campaign": campaign, "parameter": parameter, "method": method, "n": 0,
            "value": math.nan, "ci_low": math.nan, "ci_high": math.nan, "identifiable": False,
            "status": "failed", "reason": str(exc), "details": ""}


def identify_campaign(campaign_dir: str | Path, processed_dir: str | Path,
                      out_dir: str | Path | None = None,
                      threshold: float = SENSITIVITY_THRESHOLD,
                      mu_range: tuple[float, float] = MU_RANGE) -> list[dict[str, Any]]:
    """Identify ζ and μ of one campaign and write its ``identified.csv`` and point table.

    Parameters
    ----------
    campaign_dir : path
        ``data/raw/<campaign>`` (its ``campaign.yaml``: facility and rotor).  The campaign's
        name in the outputs is the folder's name.
    processed_dir : path
        ``data/processed/<campaign>``: ``test_points.csv``, ``ringdowns.csv`` and the
        calibrated ring-down records ``records/<run_id>.h5`` are read from it.
    out_dir : path, optional
        Where ``identified.csv`` and ``identification_points.csv`` are written (default:
        ``processed_dir``).
    threshold : float
        Sensitivity below which a test point is left out of the μ fit.
    mu_range : (float, float)
        Search range of μ.

    Returns
    -------
    list of dict
        The rows of ``identified.csv``: ``zeta`` (bench and loaded ring-downs) and
        ``mu_no_bearing``/``mu_bearing`` (forced responses, loaded ring-downs), each with its
        status.

    Raises
    ------
    ConfigError
        If ``campaign.yaml`` or the rotor it names is invalid.
    """
    folder = Path(campaign_dir)
    name = folder.name
    camp = load_campaign(folder)
    problems = rotor_problems(camp)     # a rotor file outside the campaign, unsafe or invalid
    if problems:
        raise ConfigError("; ".join(str(p) for p in problems))
    rotor = load_rotor(rotor_file(camp))
    facility = camp.data["facility"]
    processed = Path(processed_dir)
    records = processed / "records"
    rd_rows = read_csv(processed / "ringdowns.csv") if (processed / "ringdowns.csv").is_file() \
        else []
    tp_rows = read_csv(processed / "test_points.csv") \
        if (processed / "test_points.csv").is_file() else []
    rows: list[dict[str, Any]] = []
    points: list[dict[str, Any]] = []
    zeta_row, zeta_points = identify_zeta(rd_rows, name, records)
    rows.append(zeta_row)
    points += zeta_points
    try:
        loaded_rows, loaded_points = identify_loaded_ringdowns(rotor, rd_rows, facility, name,
                                                               records)
    except SmartrotorError as exc:
        loaded_rows, loaded_points = [failed_row(name, "mu", METHODS["loaded_ringdown"], exc)], []
    zeta = None
    best = identified_values([zeta_row, *loaded_rows]).get("zeta")
    if best is not None:
        zeta = (best["value"], (best["ci_high"] - best["ci_low"])
                / (2 * special.ndtri(0.5 + CONFIDENCE / 2)), best["method"])
    try:
        fits = fit_groups(rotor, tp_rows, facility, zeta, mu_range, threshold)
        rows += [f.row(name) for f in fits]
        points += _mu_point_rows(name, fits)
        if not fits:
            rows.append({**failed_row(name, "mu_" + ("bearing" if rotor.friction.bearing_installed
                                                  else "no_bearing"),
                                   METHODS["forced_response"], InputError("")),
                         "status": "no_data", "reason": "no response test points"
                         + ("" if tp_rows else " (test_points.csv empty or missing)")})
    except SmartrotorError as exc:
        rows.append(failed_row(name, "mu", METHODS["forced_response"], exc))
    rows += loaded_rows
    points += loaded_points
    out = Path(out_dir) if out_dir is not None else processed
    write_csv(out / IDENTIFIED_FILE, COLUMNS, rows)
    write_csv(out / POINTS_FILE, POINT_COLUMNS, points)
    return rows


def gather_identified(identified_files: Iterable[str | Path],
                      out_csv: str | Path) -> list[dict[str, Any]]:
    """Write ``identified_parameters.csv``: the rows of every campaign's ``identified.csv``.

    A missing or unreadable file gets a ``failed`` row naming it (campaign: its folder name),
    so no campaign vanishes silently.
    """
    rows: list[dict[str, Any]] = []
    for path in identified_files:
        path = Path(path)
        try:
            table = read_csv(path)
        except (OSError, SmartrotorError) as exc:
            table = None
            message = f"{path}: cannot read ({exc})"
        if not path.is_file():
            table, message = None, f"{path}: no such file"
        if table is None:
            rows.append(failed_row(path.parent.name, "", "", InputError(message)))
            continue
        rows.extend({c: r.get(c) for c in COLUMNS} for r in table)
    write_csv(out_csv, COLUMNS, rows)
    return rows


def identify_all(campaigns: Sequence[tuple[str | Path, str | Path]],
                 out_csv: str | Path) -> list[dict[str, Any]]:
    """Identify every campaign ``(raw folder, processed folder)`` and gather the table.

    A campaign whose identification fails gets a row with the error, so nothing vanishes.
    """
    files = []
    for raw, processed in campaigns:
        try:
            identify_campaign(raw, processed)
        except SmartrotorError as exc:
            write_csv(Path(processed) / IDENTIFIED_FILE, COLUMNS,
                      [failed_row(Path(raw).name, "", "", exc)])
        files.append(Path(processed) / IDENTIFIED_FILE)
    return gather_identified(files, out_csv)


def write_identified(rows: Sequence[Mapping[str, Any]], path: str | Path) -> Path:
    """Write rows of identified parameters (``identified.csv`` columns) atomically."""
    return write_csv(path, COLUMNS, rows)


def write_identified_rotor(rotor_path: str | Path, rows: Iterable[Mapping[str, Any]],
                           out: str | Path, campaign: str,
                           date: _dt.date | None = None) -> Path:
    """Write a rotor YAML file with the identified ζ and μ (``source: identified``).

    The other values are those of ``rotor_path``, unchanged (YAML comments are not kept); each
    identified value's note names the campaign, the date, the method and the 95 % interval.
    The file is checked by loading it (:func:`smartrotor.config.load_rotor`).

    Raises
    ------
    InputError
        If nothing was identified (no file is written).
    """
    import yaml

    values = identified_values(rows)
    if not values:
        raise InputError(f"campaign {campaign!r}: no parameter identified, no rotor file "
                         "written")
    date = date or _dt.date.today()
    data = yaml.load(Path(rotor_path).read_text(encoding="utf8"), Loader=safe_loader())
    for parameter, v in values.items():
        section, key = MODEL_KEYS[parameter].split(".")
        data[section][key] = {
            "value": float(f"{v['value']:.6g}"), "unit": "", "source": "identified",
            "note": (f"identified from campaign {campaign} on {date.isoformat()} "
                     f"({v['method']}; 95 % interval {v['ci_low']:.4g} to {v['ci_high']:.4g}) "
                     f"by smartrotor identify")}
    data["description"] = (str(data.get("description", "")).strip()
                           + f" Identified parameters from campaign {campaign} "
                             f"({date.isoformat()}).")
    header = (f"# Rotor {data.get('name')} with the parameters identified from campaign "
              f"{campaign} on {date.isoformat()}\n# (smartrotor identify --write-rotor; other "
              f"values from {Path(rotor_path).name}).\n")
    text = header + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
    path = atomic_write_text(Path(out), text)
    load_rotor(path)
    return path
