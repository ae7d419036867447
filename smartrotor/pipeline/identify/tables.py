"""The tables of the identification: columns, file names, method names, confidence."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from smartrotor.fileio import csv_number
from smartrotor.units import yes_no

#: Columns of ``identified.csv`` and ``identified_parameters.csv``.
COLUMNS = ["campaign", "parameter", "value", "ci_low", "ci_high", "method", "n", "status",
           "identifiable", "reason", "details"]
#: Columns of ``identification_points.csv`` (one row per test point and ring-down).
POINT_COLUMNS = [
    "campaign", "run_id", "kind", "series", "parameter", "rpm", "excitation_hz", "bearing",
    "used", "exclusion", "measured_amplitude_deg", "model_amplitude_deg", "residual_pct",
    "dlnA_dlnmu", "dlnA_dlnzeta", "time_elements",
    "zeta_decay", "zeta_decay_std", "zeta_model", "frequency_hz", "friction_amplitude_deg",
    "friction_amplitude_std_deg", "friction_moment_Nm", "mu", "mu_std", "half_cycles",
]
IDENTIFIED_FILE = "identified.csv"
POINTS_FILE = "identification_points.csv"

#: level of every interval
CONFIDENCE = 0.95
METHODS = {
    "forced_response": "forced_response_profile",
    "bench_ringdown": "bench_ringdown_moving_block",
    "loaded_ringdown": "loaded_ringdown_coulomb",
}


def row_flag(row: Mapping[str, Any], key: str) -> bool | None:
    """Return the yes/no value of ``row[key]`` (None when blank or absent)."""
    value = row.get(key)
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    return yes_no(value)


def point_row(campaign: str, row: Mapping[str, Any], kind: str, **values: Any) -> dict:
    """Return a row of ``identification_points.csv`` for one test point or ring-down."""
    out = {"campaign": campaign, "run_id": row.get("run_id"), "kind": kind,
           "series": row.get("series"), "rpm": csv_number(row, "measured_rpm")
           or csv_number(row, "rpm"), "excitation_hz": csv_number(row, "excitation_hz")}
    out.update(values)
    return out


