"""predictions.csv: the coupled model at every test point (smartrotor.pipeline.predictions).

Reference: :func:`smartrotor.predict` called directly at the same conditions (the table must be
that, row by row), and the run-sheet/test-point conventions of design.md.
"""

import csv
import hashlib
import shutil
from pathlib import Path

import pytest

from smartrotor import load_rotor, predict
from smartrotor.errors import InputError
from smartrotor.physics.model import ModelCache
from smartrotor.pipeline.predictions import (
    COLUMNS,
    conditions,
    predict_campaign,
    predict_test_points,
)

EXAMPLE = Path(__file__).resolve().parents[2] / "data" / "raw" / "rig-froude-hover"


def test_measured_conditions_take_precedence_over_the_run_sheet():
    row = {"rpm": "900", "measured_rpm": "899.5", "excitation_hz": "15",
           "drive_frequency_hz": "15.01", "voltage_rms": "95", "ac_bias": "", "bearing": "false"}
    kw = conditions(row, "hover_stand")
    assert kw["rpm"] == 899.5 and kw["excitation_hz"] == 15.01
    assert kw["ac_bias"] == 1.0 and kw["collective_deg"] == 0.0
    assert kw["environment"] == "hover" and kw["bearing"] is False
    nominal = conditions({"rpm": 2000, "excitation_hz": 10, "voltage_rms": 95},
                         "vacuum_chamber")
    assert nominal["rpm"] == 2000 and nominal["environment"] == "vacuum"
    assert "bearing" not in nominal            # the configuration's default


@pytest.mark.parametrize("row, phrase", [
    ({"excitation_hz": 15, "voltage_rms": 95}, "rpm missing"),
    ({"rpm": 900, "voltage_rms": 95}, "excitation_hz missing"),
    ({"rpm": 900, "excitation_hz": "abc", "voltage_rms": 95}, "excitation_hz missing"),
    ({"rpm": 900, "excitation_hz": 15}, "voltage_rms missing"),
])
def test_missing_conditions_are_named(row, phrase):
    with pytest.raises(InputError, match=phrase):
        conditions(row, "hover_stand")
    with pytest.raises(InputError, match="facility"):
        conditions({"rpm": 1, "excitation_hz": 1, "voltage_rms": 1}, "wind_tunnel")


def test_rows_equal_direct_predictions_and_bad_rows_carry_their_error():
    rotor = load_rotor("froude")
    rows = [
        {"run_id": "a", "rpm": 900, "excitation_hz": 30, "voltage_rms": 95, "collective_deg": 6},
        {"run_id": "b", "rpm": 900, "excitation_hz": 45, "voltage_rms": -5},
        {"run_id": "c", "rpm": 600, "excitation_hz": 20, "voltage_rms": 80},
    ]
    out = predict_test_points(rotor, rows, "hover_stand")
    assert [r["run_id"] for r in out] == ["a", "b", "c"]
    direct = predict(rotor, rpm=900, excitation_hz=30, voltage_rms=95, collective_deg=6,
                     cache=ModelCache())
    assert out[0]["flap_amplitude_deg"] == pytest.approx(direct.flap_amplitude_deg, rel=1e-9)
    assert out[0]["root_vertical_shear_amplitude_N"] == pytest.approx(
        direct.root_vertical_shear_amplitude_N, rel=1e-9)
    assert out[0]["harmonic"] == pytest.approx(2.0)
    assert out[0]["converged"] is True and not out[0].get("error")
    assert "flap_amplitude_deg" not in out[1] and "voltage" in out[1]["error"]
    assert out[2]["flap_amplitude_deg"] > 0


def _demo_points(tmp_path: Path, excitation_hz: str, measured_rpm: str) -> tuple[Path, Path]:
    """A campaign folder and a test-point table: p1 ok at 900 rpm, p2 failed without a drive."""
    campaign = tmp_path / "raw" / "demo"
    campaign.mkdir(parents=True)
    shutil.copy(EXAMPLE / "campaign.yaml", campaign / "campaign.yaml")
    points = tmp_path / "test_points.csv"
    with open(points, "w", newline="", encoding="utf8") as handle:
        w = csv.writer(handle)
        w.writerow(["run_id", "test", "series", "rpm", "excitation_hz", "voltage_rms", "ac_bias",
                    "collective_deg", "bearing", "status", "measured_rpm"])
        w.writerow(["p1", "response", "s", "900", excitation_hz, "95", "1", "0", "false", "ok",
                    measured_rpm])
        w.writerow(["p2", "response", "s", "900", "", "95", "1", "0", "false", "failed", ""])
    return campaign, points


def test_campaign_predictions_file(tmp_path):
    campaign, points = _demo_points(tmp_path, "15", "900.2")
    out = tmp_path / "processed" / "demo" / "predictions.csv"
    assert predict_campaign(campaign, points, out) == 2
    with open(out, newline="", encoding="utf8") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0]) == COLUMNS
    assert table[0]["rpm"] == "900.2" and table[0]["converged"] == "true"
    assert float(table[0]["flap_amplitude_deg"]) > 0
    assert table[1]["flap_amplitude_deg"] == "" and "excitation_hz missing" in table[1]["error"]
    rotor_file = Path(load_rotor("froude").source_file)
    assert table[0]["rotor_sha256"] == hashlib.sha256(rotor_file.read_bytes()).hexdigest()
    assert [p.name for p in out.parent.iterdir()] == ["predictions.csv"]   # no temp files


def test_identified_columns_are_the_model_at_the_identified_parameters(tmp_path):
    # reference: smartrotor.predict with mu and zeta overridden to the identified values
    from smartrotor.pipeline.identify import write_identified

    campaign, points = _demo_points(tmp_path, "30", "")
    identified = tmp_path / "identified.csv"
    write_identified([
        {"campaign": "demo", "parameter": "zeta", "value": 0.18, "ci_low": 0.17, "ci_high": 0.19,
         "method": "bench_ringdown_moving_block", "n": 3, "status": "ok", "identifiable": True},
        {"campaign": "demo", "parameter": "mu_no_bearing", "value": 0.09, "ci_low": 0.08,
         "ci_high": 0.1, "method": "forced_response_profile", "n": 5, "status": "ok",
         "identifiable": True}], identified)
    out = tmp_path / "predictions.csv"
    assert predict_campaign(campaign, points, out, identified=identified) == 2
    with open(out, newline="", encoding="utf8") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0]) == COLUMNS
    row = table[0]
    configured = predict("froude", rpm=900, excitation_hz=30, voltage_rms=95,
                         cache=ModelCache())
    direct = predict("froude", rpm=900, excitation_hz=30, voltage_rms=95, mu=0.09, zeta=0.18,
                     cache=ModelCache())
    assert float(row["flap_amplitude_deg"]) == pytest.approx(configured.flap_amplitude_deg,
                                                             rel=1e-9)
    assert float(row["flap_amplitude_identified_deg"]) == pytest.approx(
        direct.flap_amplitude_deg, rel=1e-9)
    assert float(row["flap_phase_identified_deg"]) == pytest.approx(direct.flap_phase_deg,
                                                                    rel=1e-9)
    assert float(row["thrust_amplitude_identified_N"]) == pytest.approx(
        direct.thrust_amplitude_N, rel=1e-9)
    assert float(row["mu_identified"]) == 0.09 and float(row["zeta_identified"]) == 0.18
    configured_mu = load_rotor("froude").friction.mu_no_bearing
    assert float(row["mu"]) == configured_mu and float(row["zeta"]) == 0.2
    assert row["converged_identified"] == "true"
    assert "mu_no_bearing 0.09 (forced_response_profile)" in row["identified_source"]
    assert "mu_bearing configured" in row["identified_source"]
    assert table[1]["flap_amplitude_identified_deg"] == ""
    # without an identified.csv the identified columns stay empty
    assert predict_campaign(campaign, points, out) == 2
    with open(out, newline="", encoding="utf8") as handle:
        plain = list(csv.DictReader(handle))
    assert plain[0]["flap_amplitude_identified_deg"] == "" and plain[0]["mu_identified"] == ""


def test_conditions_take_the_chamber_pressure_of_the_run_sheet():
    """Reference: the run-sheet column pressure_mbar, used in the vacuum chamber only."""
    row = {"rpm": "2000", "excitation_hz": "10", "voltage_rms": "95", "pressure_mbar": "1.5"}
    assert conditions(row, "vacuum_chamber")["pressure_mbar"] == 1.5
    assert "pressure_mbar" not in conditions(row, "hover_stand")
    assert "pressure_mbar" not in conditions({**row, "pressure_mbar": ""}, "vacuum_chamber")


@pytest.mark.parametrize("field, value, phrase", [
    ("excitation_hz", 1e308, "excitation frequency"),   # the schema takes it; it overflowed
    ("rpm", 1e308, "rpm"),                              # OverflowError before
    ("rpm", 20000, "tip Mach number"),                  # supersonic tip: no subsonic aero
])
def test_extreme_run_sheet_values_fail_their_row_not_the_campaign(field, value, phrase):
    # found by fuzzing (session 11): each raised out of predict_test_points and stopped the run
    rotor = load_rotor("froude")
    rows = [{"run_id": "a", "rpm": 900, "excitation_hz": 30, "voltage_rms": 95},
            {"run_id": "b", "rpm": 900, "excitation_hz": 30, "voltage_rms": 95, field: value}]
    out = predict_test_points(rotor, rows, "hover_stand")
    assert out[0]["flap_amplitude_deg"] > 0 and not out[0].get("error")
    assert "flap_amplitude_deg" not in out[1] and phrase in out[1]["error"]
