"""Model curves of a campaign: the coupled model along each test series (``model_curves.csv``).

A test series sweeps one quantity — rotor speed or drive frequency — at otherwise fixed
conditions.  Here the model is evaluated densely along it (``n_points`` conditions from the
smallest to the largest value the series measured, :func:`smartrotor.predict_sweep`) so that the
report draws the model as a curve rather than as straight segments between test points, and at
every test point itself (for the residuals), both

- at the **configured** parameters (the rotor file's μ and ζ), and
- at the **identified** ones, when the campaign has them: the rotor of
  :func:`smartrotor.pipeline.identified.identified_rotor` (per parameter the ``ok``,
  identifiable row of ``identified.csv`` with the narrowest interval — the model of the
  identified columns of ``predictions.csv``, so the curves pass through those values).

The report only plots this table; nothing here draws.  Columns carry their units:

``series``, ``curve`` (``configured`` | ``identified``), ``kind`` (``sweep`` | ``test_point``),
``run_id`` (test points), ``swept`` (``rpm`` | ``excitation_hz``), the conditions (``rpm``,
``excitation_hz``, ``harmonic_per_rev``, ``voltage_rms``, ``ac_bias``, ``collective_deg``,
``bearing``, ``environment``), the parameters used (``mu``, ``zeta``), the outputs
(``flap_amplitude_deg``, ``flap_phase_deg``, ``thrust_amplitude_N``, ``thrust_phase_deg``,
``flap_moment_amplitude_Nm`` — root flap moment of one blade —, ``torque_amplitude_Nm`` — rotor
torque, n_blades × the root torque of one blade —), ``converged``, ``stable`` and ``error``.

Cost: one prediction per row (about 15–100 ms each with friction on this machine, see
``benchmarks/test_curves_bench.py``); points of a frequency sweep share the assembled model, an
rpm sweep assembles one per speed.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import ConfigError, InputError, SmartrotorError
from smartrotor.fileio import csv_number, read_csv, write_csv
from smartrotor.physics.model import ModelCache, predict
from smartrotor.pipeline.campaigns import rotor_file
from smartrotor.pipeline.identified import identified_rotor
from smartrotor.pipeline.points import ENVIRONMENT, conditions
from smartrotor.records.campaign import load_campaign
from smartrotor.units import yes_no

#: default number of conditions along a swept variable (50–200 asked; 50 keeps a Froude rpm
#: sweep, one model assembly per speed, near 5 s per curve)
N_POINTS = 50

COLUMNS = [
    "series", "curve", "kind", "run_id", "swept",
    "rpm", "excitation_hz", "harmonic_per_rev", "voltage_rms", "ac_bias", "collective_deg",
    "bearing", "environment", "mu", "zeta",
    "flap_amplitude_deg", "flap_phase_deg", "thrust_amplitude_N", "thrust_phase_deg",
    "flap_moment_amplitude_Nm", "torque_amplitude_Nm",
    "converged", "stable", "error",
]


def _spread(values: Sequence[float]) -> float:
    if len(values) < 2:
        return 0.0
    return (max(values) - min(values)) / max(abs(max(values)), 1e-9)


def _measured(row: Mapping[str, Any], key: str) -> float | None:
    """Return the measured rpm / drive frequency, else the run sheet's."""
    alt = {"rpm": "measured_rpm", "excitation_hz": "drive_frequency_hz"}[key]
    value = csv_number(row, alt)
    return csv_number(row, key) if value is None else value


def swept_variable(rows: Sequence[Mapping[str, Any]]) -> str:
    """Return what a series sweeps: ``rpm`` or ``excitation_hz`` (the larger relative spread).

    Parameters
    ----------
    rows : sequence of mapping
        The series' test points (``rpm`` [rpm], ``excitation_hz`` [Hz]).
    """
    spreads = {}
    for key in ("rpm", "excitation_hz"):
        spreads[key] = _spread([v for r in rows if (v := _measured(r, key)) is not None])
    return "rpm" if spreads["rpm"] > spreads["excitation_hz"] else "excitation_hz"


def _median(rows: Sequence[Mapping[str, Any]], key: str, default: float) -> float:
    vals = [v for r in rows if (v := csv_number(r, key)) is not None]
    return float(np.median(vals)) if vals else default


def _evaluate(rotor: Rotor, kw: Mapping[str, Any], cache: ModelCache) -> dict[str, Any]:
    rec: dict[str, Any] = {}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)   # reported in the row
            p = predict(rotor, cache=cache, **kw)
    except SmartrotorError as exc:
        rec["error"] = str(exc)
        return rec
    rec.update(
        flap_amplitude_deg=p.flap_amplitude_deg, flap_phase_deg=p.flap_phase_deg,
        thrust_amplitude_N=p.thrust_amplitude_N,
        thrust_phase_deg=p.root_vertical_shear_phase_deg,
        flap_moment_amplitude_Nm=p.root_flap_moment_amplitude_Nm,
        torque_amplitude_Nm=rotor.rotor.n_blades * p.root_torque_amplitude_Nm,
        converged=p.converged, stable=p.stable, mu=p.parameters["mu"],
        zeta=p.parameters["zeta"])
    if not p.converged:
        rec["error"] = "solution did not converge"
    elif not p.stable:
        rec["error"] = "coupled system unstable at this condition"
    elif not p.within_model_range:
        rec["error"] = f"beyond the model's range: {p.model_range_note}"
    return rec


def model_curves(rotor: Rotor, test_points: Sequence[Mapping[str, Any]], facility: str,
                 identified: Sequence[Mapping[str, Any]] = (), campaign: str | None = None,
                 n_points: int = N_POINTS) -> list[dict[str, Any]]:
    """Rows of ``model_curves.csv`` (see the module docstring).

    Parameters
    ----------
    rotor : Rotor
    test_points : sequence of mapping
        Rows of ``test_points.csv``; response rows with ``status`` ok are used.
    facility : {"hover_stand", "vacuum_chamber"}
    identified : sequence of mapping
        Rows of ``identified.csv`` or ``identified_parameters.csv``.
    campaign : str, optional
        Keep only identified rows of this campaign.
    n_points : int
        Conditions along each swept variable (50–200; a series of one point gets none).

    Raises
    ------
    InputError
        If ``n_points`` is outside 2–1000 or the facility unknown.
    """
    if not 2 <= int(n_points) <= 1000:
        raise InputError(f"n_points must be between 2 and 1000 (got {n_points})")
    if facility not in ENVIRONMENT:
        raise InputError(f"facility must be one of {', '.join(ENVIRONMENT)} (got {facility!r})")
    identified_model, values = identified_rotor(rotor, identified, campaign)
    models = {"configured": rotor}
    if values:
        models["identified"] = identified_model
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in test_points:
        if (r.get("test") or "response") != "response" or (r.get("status") or "ok") != "ok":
            continue
        groups.setdefault(str(r.get("series") or ""), []).append(r)
    out: list[dict[str, Any]] = []
    for series, rows in groups.items():
        swept = swept_variable(rows)
        fixed = "excitation_hz" if swept == "rpm" else "rpm"
        bearings = [b for r in rows if (b := yes_no(r.get("bearing"))) is not None]
        bearing = max(set(bearings), key=bearings.count) if bearings \
            else rotor.friction.bearing_installed
        common = dict(voltage_rms=_median(rows, "voltage_rms", rotor.drive.rated_voltage_rms),
                      ac_bias=_median(rows, "ac_bias", 1.0),
                      collective_deg=_median(rows, "collective_deg", 0.0),
                      environment=ENVIRONMENT[facility], bearing=bearing)
        common[fixed] = _median(rows, fixed, float("nan"))
        values = [v for r in rows if (v := _measured(r, swept)) is not None]
        grid = np.linspace(min(values), max(values), int(n_points)) if len(values) >= 2 \
            and max(values) > min(values) else np.array([])
        for curve, model in models.items():
            cache = ModelCache()
            for x in grid:
                kw = {**common, swept: float(x)}
                rec = {"series": series, "curve": curve, "kind": "sweep", "swept": swept, **kw}
                rec.update(_evaluate(model, kw, cache))
                out.append(rec)
            for r in rows:
                rec = {"series": series, "curve": curve, "kind": "test_point",
                       "run_id": r.get("run_id"), "swept": swept}
                try:
                    kw = conditions(r, facility)
                except InputError as exc:
                    rec["error"] = str(exc)
                    out.append(rec)
                    continue
                kw.setdefault("bearing", bearing)
                rec.update(kw)
                rec.update(_evaluate(model, kw, cache))
                out.append(rec)
    for rec in out:
        rpm, hz = rec.get("rpm"), rec.get("excitation_hz")
        if rpm and hz and rpm > 0 and math.isfinite(hz):
            rec["harmonic_per_rev"] = hz / (rpm / 60.0)
    return out


def write_model_curves(campaign_dir: str | Path, test_points_csv: str | Path,
                       identified_csv_or_rows: str | Path | Sequence[Mapping[str, Any]] | None,
                       out_csv: str | Path, n_points: int = N_POINTS) -> int:
    """Write ``data/processed/<campaign>/model_curves.csv`` atomically; return its row count.

    Parameters
    ----------
    campaign_dir : path
        ``data/raw/<campaign>`` (``campaign.yaml``: facility and rotor).
    test_points_csv : path
        The campaign's ``test_points.csv``.
    identified_csv_or_rows : path or sequence of mapping or None
        ``identified.csv`` of the campaign, ``identified_parameters.csv`` (rows of other
        campaigns are ignored), the rows themselves, or None (configured curves only).  A path
        that does not exist counts as no identified values.
    out_csv : path
        Output table.
    n_points : int
        Conditions along each swept variable.

    Raises
    ------
    ConfigError
        If ``campaign.yaml`` or its rotor is invalid (the message names the file).
    """
    folder = Path(campaign_dir)
    camp = load_campaign(folder)
    try:
        rotor = load_rotor(rotor_file(camp))
    except ConfigError as exc:
        raise ConfigError(f"{folder / 'campaign.yaml'}: key 'rotor': {exc}") from exc
    if identified_csv_or_rows is None:
        identified: Sequence[Mapping[str, Any]] = []
    elif isinstance(identified_csv_or_rows, (str, Path)):
        identified = read_csv(identified_csv_or_rows)
    else:
        identified = identified_csv_or_rows
    rows = model_curves(rotor, read_csv(test_points_csv), camp.data["facility"], identified,
                        camp.name, n_points)
    write_csv(out_csv, COLUMNS, rows)
    return len(rows)


__all__ = ["COLUMNS", "N_POINTS", "model_curves", "swept_variable",
           "write_model_curves"]
