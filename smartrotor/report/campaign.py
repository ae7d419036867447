"""Per-campaign correlation page ``reports/<campaign>.html``: measurement against the model.

Reads what the pipeline wrote for one campaign (``data/processed/<campaign>/``):
``test_points.csv`` (measured, with the noise floor of every harmonic estimate),
``predictions.csv`` (the model at each test point), ``model_curves.csv`` (the model densely along
each series, at configured and identified parameters — :mod:`smartrotor.pipeline.curves`),
``ringdowns.csv``, the per-record summaries ``records/<run>.json`` (quality-flag messages, raw
SHA-256) and the calibrated records ``records/<run>.h5`` (ring-down detail and spectra are
recomputed from them).  The campaign folder (``data/raw/<campaign>/campaign.yaml``) gives the
description, facility, rotor and the ``synthetic`` label.

The page is one self-contained file: every figure is embedded as an SVG ``data:`` URI, so it can
be e-mailed as it is; the figures are also written as SVG files under
``reports/figures/<campaign>/`` (for ``snakemake --report``).  Links to the CSV and HDF5 outputs
are relative, so they work from ``file://`` beside ``data/processed``.  Every text from the
campaign folder is escaped by the template.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any
from urllib.parse import quote

import numpy as np

from smartrotor._version import __version__
from smartrotor.errors import SmartrotorError
from smartrotor.fileio import atomic_write, atomic_write_text, csv_number, read_csv, sha256_of
from smartrotor.pipeline.identified import identified_values
from smartrotor.report import figures as fg
from smartrotor.report.html import (
    SYMBOLS,
    data_uri,
    environment,
    format_number,
    generated_time,
    identified_view,
)
from smartrotor.units import yes_no


def correlation_rows(test_points: Sequence[Mapping[str, Any]],
                     predictions: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One row per response test point: measured and predicted flap, thrust, relative errors.

    ``flap_err_pct`` = 100 (model − test) / test [%] (the model's error against the test).

    Parameters
    ----------
    test_points : sequence of mapping
        Rows of ``test_points.csv`` (measured).
    predictions : sequence of mapping
        Rows of ``predictions.csv`` (the model at the same conditions), joined on ``run_id``.
    """
    pred = {p.get("run_id"): p for p in predictions}
    out = []
    for t in test_points:
        p = pred.get(t.get("run_id"), {})
        row = {"run_id": t.get("run_id"), "series": t.get("series") or "",
               "status": t.get("status"), "flags": t.get("quality_flags") or "",
               "notes": t.get("notes") or "", "file": t.get("file") or "",
               "rpm": csv_number(t, "measured_rpm") or csv_number(t, "rpm"),
               "excitation_hz": csv_number(t, "drive_frequency_hz")
               or csv_number(t, "excitation_hz"),
               "voltage_rms": csv_number(t, "voltage_rms"),
               "ac_bias": csv_number(t, "ac_bias"),
               "bearing": yes_no(t.get("bearing")),
               "collective_deg": csv_number(t, "collective_deg"),
               "flap_meas": csv_number(t, "flap_amplitude_deg"),
               "flap_std": csv_number(t, "flap_amplitude_std_deg"),
               "phase_meas": csv_number(t, "flap_phase_deg"),
               "phase_std": csv_number(t, "flap_phase_std_deg"),
               "thrust_meas": csv_number(t, "thrust_amplitude_N"),
               "thrust_std": csv_number(t, "thrust_amplitude_std_N"),
               "flap_pred": csv_number(p, "flap_amplitude_deg"),
               "phase_pred": csv_number(p, "flap_phase_deg"),
               "thrust_pred": csv_number(p, "thrust_amplitude_N"),
               "model_ok": p.get("converged") == "true" and p.get("stable") == "true"
               and p.get("within_model_range", "true") != "false",
               "model_error": p.get("error") or ("no prediction" if not p else ""),
               "error": t.get("error") or ""}
        for key in ("flap", "thrust"):
            m, q = row[f"{key}_meas"], row[f"{key}_pred"]
            row[f"{key}_err_pct"] = 100 * (q - m) / m if m and q is not None else None
        out.append(row)
    return out


def _summaries(folder: Path) -> dict[str, dict[str, Any]]:
    out = {}
    for path in sorted((folder / "records").glob("*.json")):
        try:
            out[path.stem] = json.loads(path.read_text(encoding="utf8"))
        except (OSError, ValueError):
            continue
    return out


def _campaign_info(campaign_dir: Path | None, name: str) -> dict[str, Any]:
    info: dict[str, Any] = {"name": name, "description": "", "facility": "", "rotor": "",
                            "synthetic": False, "generator": "", "error": "", "rotor_file": None}
    if campaign_dir is None:
        return info
    try:
        from smartrotor.pipeline.campaigns import rotor_file
        from smartrotor.records.campaign import load_campaign

        camp = load_campaign(campaign_dir)
        info.update(name=camp.name, description=str(camp.data.get("description", "")),
                    facility=camp.data.get("facility", ""), rotor=camp.rotor,
                    synthetic=camp.synthetic, generator=str(camp.data.get("generator", "")))
        info["rotor_file"] = rotor_file(camp)
    except SmartrotorError as exc:
        info["error"] = str(exc)
    return info


def _rel(target: Path, page_dir: Path) -> str:
    """Return the relative URL of ``target`` from the page's folder, percent-encoded.

    A ``#``, ``%``, ``?`` or space in a folder name is part of the path, not a fragment, an
    escape or a query.
    """
    return quote(Path(os.path.relpath(target.resolve(), page_dir.resolve())).as_posix())


class _Figures:
    """Writes each SVG beside the page (for Snakemake's report) and embeds it as a data URI."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.files: list[Path] = []

    def add(self, name: str, svg: bytes) -> str:
        path = self.folder / name
        atomic_write(path, lambda tmp: tmp.write_bytes(svg))
        self.files.append(path)
        return data_uri(svg, "image/svg+xml")


def _curves(rows: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """model_curves.csv → series → {"swept", "curves": {curve: arrays}, "points": {run: ...}}."""
    keys = [q[0] for q in fg.QUANTITIES]
    out: dict[str, dict[str, Any]] = {}
    for r in rows:
        s = out.setdefault(r.get("series") or "", {"swept": r.get("swept"), "sweep": {},
                                                   "points": {}, "conditions": None,
                                                   "errors": {}})
        values = {k: csv_number(r, k) for k in keys}
        if r.get("kind") == "sweep":
            if s["conditions"] is None:
                s["conditions"] = _curve_conditions(r)
            if r.get("error"):
                s["errors"].setdefault(r.get("curve"), set()).add(str(r.get("error")))
            x = csv_number(r, str(r.get("swept")))
            if x is not None:
                s["sweep"].setdefault(r.get("curve"), []).append((x, values, r.get("rpm")))
        else:
            s["points"].setdefault(r.get("run_id"), {})[r.get("curve")] = values
    for s in out.values():
        arrays = {}
        for curve, items in s["sweep"].items():
            items.sort(key=lambda it: it[0])
            arrays[curve] = {"x": np.array([it[0] for it in items])}
            for k in keys:
                arrays[curve][k] = np.array([np.nan if it[1][k] is None else it[1][k]
                                             for it in items])
        s["curves"] = arrays
        rpms = [csv_number({"r": it[2]}, "r") for items in s["sweep"].values() for it in items]
        rpms = [v for v in rpms if v is not None]
        s["rpm_fixed"] = float(np.median(rpms)) if rpms and s["swept"] == "excitation_hz" \
            else None
    return out


def _curve_conditions(row: Mapping[str, Any]) -> str:
    """Return the fixed conditions of a series' model curve as text (from a sweep row)."""
    parts = []
    for key, fmt in (("voltage_rms", "{:.4g} V rms"), ("ac_bias", "ac bias {:.3g}"),
                     ("collective_deg", "collective {:.3g}°")):
        v = csv_number(row, key)
        if v is not None:
            parts.append(fmt.format(v))
    bearing = yes_no(row.get("bearing"))
    if bearing is not None:
        parts.append("thrust bearing" if bearing else "no thrust bearing")
    if row.get("environment"):
        parts.append(str(row.get("environment")))
    return ", ".join(parts)


def _drawn(curve: Mapping[str, Any] | None) -> bool:
    """Whether a parsed model curve has a finite value to draw."""
    return curve is not None and any(np.isfinite(v).any() for k, v in curve.items() if k != "x")


def _curve_note(info: Mapping[str, Any] | None) -> str:
    """Return what a series figure's caption says of its model curves (conditions, or why none).

    Parameters
    ----------
    info : mapping or None
        The series' entry of the parsed ``model_curves.csv`` (None: the table has no row).
    """
    if not info:
        return ""
    drawn = [c for c, a in info["curves"].items() if _drawn(a)]
    text = f"Model curves at {info['conditions']}." if info.get("conditions") else ""
    for curve in ("configured", "identified"):
        errors = sorted(info["errors"].get(curve, ()))
        if curve in info["sweep"] and curve not in drawn and errors:
            more = f" (and {len(errors) - 1} other reasons)" if len(errors) > 1 else ""
            text += f" No {curve} model curve: the model refused every condition: " \
                    f"{errors[0]}{more}."
    return text.strip()


def _swept(rows: Sequence[Mapping[str, Any]]) -> str:
    """Return what a series sweeps when model_curves.csv does not say (as pipeline.curves)."""
    def spread(key: str) -> float:
        vals = [v for r in rows if (v := csv_number(r, key)) is not None]
        return (max(vals) - min(vals)) / max(abs(max(vals)), 1e-9) if len(vals) > 1 else 0.0
    return "rpm" if spread("rpm") > spread("excitation_hz") else "excitation_hz"


def _series_plots(test_points: Sequence[Mapping[str, Any]],
                  predictions: Sequence[Mapping[str, Any]],
                  curves: dict[str, dict[str, Any]], name: str) -> list[fg.SeriesPlot]:
    pred = {p.get("run_id"): p for p in predictions}
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for t in test_points:
        if (t.get("status") or "ok") == "ok" and csv_number(t, "flap_amplitude_deg") is not None:
            groups.setdefault(t.get("series") or "", []).append(t)
    plots = []
    for series, rows in sorted(groups.items()):
        info = curves.get(series)
        swept = info["swept"] if info else _swept(rows)
        alt = {"rpm": "measured_rpm", "excitation_hz": "drive_frequency_hz"}[swept]
        quantities = [q for q in fg.QUANTITIES
                      if any(csv_number(r, q[0]) is not None for r in rows)]
        points = []
        for r in rows:
            x = csv_number(r, alt) or csv_number(r, swept)
            p: dict[str, Any] = {"x": x, "run_id": r.get("run_id"), "model": {}}
            for key, _, _, std_key, _ in quantities:
                p[key] = csv_number(r, key)
                p[std_key] = csv_number(r, std_key)
            if info and r.get("run_id") in info["points"]:
                p["model"] = info["points"][r.get("run_id")]
            elif r.get("run_id") in pred:   # no model_curves.csv: the configured model only
                q = pred[r.get("run_id")]
                p["model"] = {"configured": {
                    "flap_amplitude_deg": csv_number(q, "flap_amplitude_deg"),
                    "flap_phase_deg": csv_number(q, "flap_phase_deg"),
                    "thrust_amplitude_N": csv_number(q, "thrust_amplitude_N"),
                    "thrust_phase_deg": csv_number(q, "root_vertical_shear_phase_deg")}}
            if x is not None:
                points.append(p)
        points.sort(key=lambda p: p["x"])
        rpm_fixed = info["rpm_fixed"] if info and info["rpm_fixed"] is not None else (
            float(np.median([csv_number(r, "measured_rpm") or csv_number(r, "rpm") or 0.0
                             for r in rows]))
            if swept == "excitation_hz" else None)
        plots.append(fg.SeriesPlot(title=f"{name}: {series or '(no series)'}", swept=swept,
                                   series=series,
                                   rpm_fixed=rpm_fixed,
                                   curves=info["curves"] if info else {}, points=points,
                                   quantities=quantities))
    return plots


def _flags(summary: Mapping[str, Any] | None, codes: str) -> list[dict[str, Any]]:
    """Quality flags of a record: code, channel, message, fatal (from its JSON summary)."""
    if summary and summary.get("quality_flags"):
        return [{"code": f.get("code", ""), "channel": f.get("channel", ""),
                 "message": f.get("message", ""), "fatal": bool(f.get("fatal"))}
                for f in summary["quality_flags"]]
    return [{"code": c, "channel": "", "message": "", "fatal": False}
            for c in codes.split(";") if c]


def _ringdown_rows(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for r in rows:
        z = csv_number(r, "zeta_moving_block")
        sd = csv_number(r, "zeta_std_bootstrap")
        mean, gsd = csv_number(r, "zeta_group_mean"), csv_number(r, "zeta_group_std")
        out.append({
            "run_id": r.get("run_id"), "series": r.get("series") or "",
            "status": r.get("status") or "", "error": r.get("error") or "",
            "notes": r.get("notes") or "", "flags": r.get("quality_flags") or "",
            "exclusion": r.get("exclusion_reason") or "" if r.get("status") == "ok" else "",
            "frequency_hz": csv_number(r, "frequency_hz"), "zeta": z,
            "zeta_low": z - 1.96 * sd if z is not None and sd is not None else None,
            "zeta_high": z + 1.96 * sd if z is not None and sd is not None else None,
            "zeta_pencil": csv_number(r, "zeta_cross_check"),
            "zeta_coulomb": csv_number(r, "zeta_coulomb"),
            "friction_deg": csv_number(r, "friction_amplitude_deg"),
            "noise_deg": csv_number(r, "noise_deg"),
            "loaded": (csv_number(r, "rpm") or 0.0) > 0,
            "group_mean": mean, "group_std": gsd, "n_group": r.get("n_group") or "",
            "block_periods": r.get("block_periods") or "",
        })
    return out


def _configured_parameters(rotor_path: Path | None) -> dict[str, float]:
    if rotor_path is None:
        return {}
    try:
        from smartrotor.config import load_rotor

        rot = load_rotor(rotor_path)
    except SmartrotorError:
        return {}
    return {"zeta": rot.damping.actuator_modal_damping, "mu_bearing": rot.friction.mu_bearing,
            "mu_no_bearing": rot.friction.mu_no_bearing}


def _contributions(points: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Return what each test point and ring-down gave the identification (for the page).

    Parameters
    ----------
    points : sequence of mapping
        Rows of ``identification_points.csv`` (strings, as read).
    """
    out = []
    for r in points:
        used = yes_no(r.get("used")) is True
        out.append({"run_id": r.get("run_id") or "",
                    "kind": (r.get("kind") or "").replace("_", " "),
                    "parameter": r.get("parameter") or "", "used": used,
                    "exclusion": r.get("exclusion") or "",
                    "sensitivity": csv_number(r, "dlnA_dlnmu"),
                    "residual_pct": csv_number(r, "residual_pct"),
                    "zeta": csv_number(r, "zeta_decay"), "mu": csv_number(r, "mu")})
    return out


def write_campaign_page(processed: str | Path, html_path: str | Path,
                        identified: Sequence[Mapping[str, Any]] = (),
                        campaign_dir: str | Path | None = None,
                        figures_dir: str | Path | None = None) -> Path:
    """Write ``reports/<campaign>.html`` (self-contained) and its figures as SVG files.

    Parameters
    ----------
    processed : path
        ``data/processed/<campaign>``: ``test_points.csv``, ``ringdowns.csv``,
        ``predictions.csv``, ``model_curves.csv`` (if missing, the model appears at the test
        points only and the page says so), ``records/<run>.json`` and ``.h5``.
    html_path : path
        The page to write.
    identified : sequence of mapping
        Rows of ``identified_parameters.csv`` or of the campaign's ``identified.csv`` (those of
        this campaign are shown).
    campaign_dir : path, optional
        ``data/raw/<campaign>`` (description, facility, rotor, ``synthetic``).
    figures_dir : path, optional
        Where the SVG files go (default ``figures/<campaign>/`` beside the page).
    """
    from smartrotor.report.index import rotor_section
    from smartrotor.report.records import markers, ringdown_plot, spectrum

    folder = Path(processed)
    html_path = Path(html_path)
    page_dir = html_path.parent
    info = _campaign_info(Path(campaign_dir) if campaign_dir else None, folder.name)
    name = info["name"] = folder.name if not campaign_dir else info["name"]
    figs = _Figures(Path(figures_dir) if figures_dir else page_dir / "figures" / folder.name)
    test_points = read_csv(folder / "test_points.csv")
    predictions = read_csv(folder / "predictions.csv")
    curve_rows = read_csv(folder / "model_curves.csv")
    ringdown_csv = read_csv(folder / "ringdowns.csv")
    # only the records of the run sheet's rows: a row deleted since leaves its summary behind
    current = {str(r.get("run_id")) for r in test_points + ringdown_csv}
    summaries = {k: v for k, v in _summaries(folder).items() if k in current}
    rows = correlation_rows(test_points, predictions)
    for r in rows:
        r["flag_list"] = _flags(summaries.get(str(r["run_id"])), r["flags"])

    own = [r for r in identified if r.get("campaign") in (name, folder.name)]
    idents = [identified_view(dict(r)) for r in own]
    # the row of each parameter that the identified model uses (the dashed curves, the
    # identified columns of predictions.csv): one rule, smartrotor.pipeline.identified
    used = identified_values(own)
    for v in idents:
        u = used.get(v["parameter"])
        v["used"] = u is not None and u["method"] == v["method"]
    model_uses = [{"symbol": SYMBOLS.get(k, (k, ""))[0], "value": format_number(u["value"]),
                   "method": u["method"]} for k, u in used.items()]
    contributions = _contributions(read_csv(folder / "identification_points.csv"))
    configured = _configured_parameters(info["rotor_file"])
    for v in idents:
        v["configured"] = configured.get(v["parameter"])

    series = []
    curve_info = _curves(curve_rows)
    for i, plot in enumerate(_series_plots(test_points, predictions, curve_info, name)):
        src = figs.add(f"series-{i + 1}.svg", fg.series_figure(plot))
        series.append({"title": plot.title.split(": ", 1)[-1], "src": src, "n": len(plot.points),
                       "swept": fg.X_LABEL[plot.swept], "id": f"series-{i + 1}",
                       "has_identified": _drawn(plot.curves.get("identified")),
                       "has_curves": bool(plot.curves),
                       "note": _curve_note(curve_info.get(plot.series)),
                       "quantities": [q[1] for q in plot.quantities]})

    ringdowns = _ringdown_rows(ringdown_csv)
    for i, rd in enumerate(ringdowns):
        rd["flag_list"] = _flags(summaries.get(str(rd["run_id"])), rd["flags"])
        rd["figure"], rd["figure_error"] = None, ""
        if rd["status"] != "ok":
            continue
        try:
            plot, _ = ringdown_plot(folder / "records" / f"{rd['run_id']}.h5",
                                    f"{name}: {rd['run_id']}")
            rd["figure"] = figs.add(f"ringdown-{i + 1}.svg", fg.ringdown_figure(plot))
        except SmartrotorError as exc:
            rd["figure_error"] = str(exc)

    spectra = []
    by_run = {str(r.get("run_id")): r for r in test_points + ringdown_csv}
    for run_id, row in by_run.items():
        if row.get("status") != "ok":
            continue
        try:
            f, amp, fs = spectrum(folder / "records" / f"{run_id}.h5")
        except SmartrotorError:
            continue
        ringdown = row.get("test") == "ringdown"
        rpm = csv_number(row, "measured_rpm") or csv_number(row, "rpm")
        drive = csv_number(row, "frequency_hz") if ringdown else (
            csv_number(row, "drive_frequency_hz") or csv_number(row, "excitation_hz"))
        mk = markers(rpm, drive, drive_label="decay" if ringdown else "drive")
        top = max([m["hz"] for m in mk] + [1.0])
        f_max = min(fs / 2.0, max(1.3 * top, 4.0 * (drive or 0.0)) if mk else fs / 2.0)
        svg = fg.spectrum_figure(f"{run_id}: flap spectrum", f, amp, mk, f_max)
        spectra.append({"run_id": run_id, "src": figs.add(f"spectrum-{len(spectra) + 1}.svg",
                                                           svg),
                        "id": f"spectrum-{len(spectra) + 1}",
                        "caption": (f"{rpm:.0f} rpm, " if rpm else "") +
                                   (f"{'decay' if ringdown else 'drive'} {drive:.4g} Hz"
                                    if drive else "")})

    failed = [{"run_id": r.get("run_id"), "file": r.get("file") or "",
               "test": r.get("test") or "", "status": r.get("status"),
               "error": r.get("error") or "",
               "flags": _flags(summaries.get(str(r.get("run_id"))), r.get("quality_flags") or "")}
              for r in test_points + ringdown_csv if r.get("status") != "ok"]

    records = []
    for run_id, s in summaries.items():
        h5 = folder / "records" / f"{run_id}.h5"
        records.append({"run_id": run_id, "file": s.get("raw_file") or "",
                        "sha256": s.get("raw_sha256") or "", "status": s.get("status"),
                        "software_version": s.get("software_version") or "",
                        "h5": _rel(h5, page_dir) if h5.is_file() else None})
    outputs = []
    for fname, what in (("test_points.csv", "test points (measured)"),
                        ("ringdowns.csv", "ring-downs"),
                        ("predictions.csv", "model at the test points"),
                        ("model_curves.csv", "model along the series"),
                        ("identified.csv", "identified parameters of this campaign")):
        if (folder / fname).is_file():
            outputs.append({"name": fname, "what": what, "href": _rel(folder / fname, page_dir)})
    rotor_sha = next((p.get("rotor_sha256") for p in predictions if p.get("rotor_sha256")), "")
    rotor_file = info["rotor_file"]
    if not rotor_sha and rotor_file is not None and Path(rotor_file).is_file():
        rotor_sha = sha256_of(rotor_file)
    rotor = None
    if rotor_file is not None:
        try:
            from smartrotor.config import load_rotor

            rotor = rotor_section(load_rotor(rotor_file))
        except SmartrotorError:
            rotor = None
    versions = sorted({s.get("software_version") for s in summaries.values()
                       if s.get("software_version")} |
                      {p.get("software_version") for p in predictions
                       if p.get("software_version")})

    # the summary's model error: points whose prediction converged, is stable and within
    # the model's range (the others are marked in the table, not averaged)
    errors = [abs(r["flap_err_pct"]) for r in rows
              if r["flap_err_pct"] is not None and r["model_ok"]]
    n_model_bad = sum(1 for r in rows if r["flap_err_pct"] is not None and not r["model_ok"])
    page = environment().get_template("campaign.html.j2").render(
        version=__version__,
        generated=generated_time(),
        name=name, info=info, rows=rows, series=series, ringdowns=ringdowns, spectra=spectra,
        identified=idents, model_uses=model_uses, contributions=contributions, failed=failed,
        records=records,
        outputs=outputs,
        rotor=rotor, rotor_sha256=rotor_sha,
        rotor_file=Path(rotor_file).name if rotor_file is not None else "",
        versions=versions, has_curves=bool(curve_rows),
        has_thrust=any(r["thrust_meas"] is not None for r in rows),
        n_points=len(rows), n_compared=len(errors), n_model_bad=n_model_bad,
        median_error=float(np.median(errors)) if errors else None,
        max_error=max(errors) if errors else None,
        n_ok=sum(1 for r in rows if r["status"] == "ok"),
        n_ringdowns=len(ringdowns))
    return atomic_write_text(html_path, page)


__all__ = ["correlation_rows", "write_campaign_page"]
