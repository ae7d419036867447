"""Model curves along each test series (smartrotor.pipeline.curves).

References: :func:`smartrotor.predict` called directly at the same conditions (with the
identified ``mu=`` / ``zeta=`` the identified curve must use, μ chosen by the bearing), and
``predictions.csv`` written by :func:`smartrotor.pipeline.predictions.predict_campaign` for the
configured and the identified model at the test points (the same rule picks the identified
values: docs/identification.md).
"""

import csv

import pytest

import smartrotor
from smartrotor.errors import InputError
from smartrotor.fileio import read_csv
from smartrotor.pipeline.curves import (
    model_curves,
    swept_variable,
    write_model_curves,
)
from smartrotor.pipeline.predictions import predict_campaign

CAMPAIGN_YAML = """\
name: vac
facility: vacuum_chamber
rotor: mach
channels: {Hall: flap}
"""


def _points():
    rows = []
    for i, rpm in enumerate((1000, 1500, 2000)):
        for bearing in ("true", "false"):
            rows.append({"run_id": f"r{i}-{bearing}", "test": "response", "status": "ok",
                         "series": f"rpm-10Hz-{'bearing' if bearing == 'true' else 'free'}",
                         "rpm": rpm, "measured_rpm": rpm * 1.001, "excitation_hz": 10,
                         "drive_frequency_hz": 10.0, "voltage_rms": 95, "ac_bias": 3,
                         "collective_deg": 0, "bearing": bearing})
    rows.append({"run_id": "bad", "test": "response", "status": "failed", "series": "x",
                 "rpm": 100, "excitation_hz": 10, "voltage_rms": 95, "ac_bias": 3,
                 "bearing": "true"})
    return rows


def _row(campaign, parameter, value, lo, hi, method, status="ok", identifiable="true"):
    return {"campaign": campaign, "parameter": parameter, "value": value, "ci_low": lo,
            "ci_high": hi, "method": method, "status": status, "identifiable": identifiable}


IDENT = [_row("vac", "zeta", "0.15", "0.14", "0.16", "bench_ringdown_moving_block"),
         # a wider interval: not the one used, although it comes last
         _row("vac", "zeta", "0.17", "0.12", "0.22", "loaded_ringdown_coulomb"),
         _row("vac", "mu_bearing", "0.2", "0.19", "0.21", "forced_response_profile"),
         _row("vac", "mu_bearing", "0.9", "0.89", "0.91", "loaded_ringdown_coulomb",
              status="at_bound"),
         _row("vac", "mu_no_bearing", "0.4", "0.35", "0.45", "forced_response_profile"),
         _row("vac", "mu_no_bearing", "0.8", "0.79", "0.81", "loaded_ringdown_coulomb",
              identifiable="false"),
         _row("other", "zeta", "0.9", "0.89", "0.91", "bench_ringdown_moving_block"),
         {"campaign": "vac", "parameter": "", "value": "", "method": "failed: x"}]


@pytest.fixture(scope="module")
def curves():
    rotor = smartrotor.load_rotor("mach")
    return model_curves(rotor, _points(), "vacuum_chamber", IDENT, "vac", n_points=4)


def test_the_identified_curve_uses_the_rows_the_predictions_use(curves):
    """Of this campaign, ok and identifiable, the narrowest interval (not the last row)."""
    ident = [r for r in curves if r["curve"] == "identified"]
    assert {(r["bearing"], r["mu"], r["zeta"]) for r in ident} == {(True, 0.2, 0.15),
                                                                   (False, 0.4, 0.15)}


def test_swept_variable():
    assert swept_variable(_points()[:6]) == "rpm"
    freq = [{"rpm": 900, "excitation_hz": f} for f in (15, 30, 45)]
    assert swept_variable(freq) == "excitation_hz"


def test_grid_spans_the_measured_range(curves):
    sweep = [r for r in curves if r["kind"] == "sweep" and r["curve"] == "configured"
             and r["series"] == "rpm-10Hz-bearing"]
    assert [r["rpm"] for r in sweep] == pytest.approx([1001, 1334.6666667, 1668.3333333, 2002])
    assert {r["swept"] for r in sweep} == {"rpm"}
    assert all(r["excitation_hz"] == 10 and r["ac_bias"] == 3 and r["bearing"] is True
               for r in sweep)
    assert not [r for r in curves if r["series"] == "x"]      # failed point: no series


@pytest.mark.parametrize("series, bearing, mu", [("rpm-10Hz-bearing", True, 0.2),
                                                 ("rpm-10Hz-free", False, 0.4)])
def test_identified_curve_is_predict_with_the_identified_values(curves, series, bearing, mu):
    rows = [r for r in curves if r["series"] == series and r["kind"] == "sweep"]
    ident = [r for r in rows if r["curve"] == "identified"]
    conf = [r for r in rows if r["curve"] == "configured"]
    assert len(ident) == len(conf) == 4
    r = ident[2]
    ref = smartrotor.predict("mach", rpm=r["rpm"], excitation_hz=10, voltage_rms=95, ac_bias=3,
                             environment="vacuum", bearing=bearing, mu=mu, zeta=0.15)
    assert r["mu"] == mu and r["zeta"] == 0.15
    assert r["flap_amplitude_deg"] == pytest.approx(ref.flap_amplitude_deg, rel=1e-9)
    assert r["flap_phase_deg"] == pytest.approx(ref.flap_phase_deg, abs=1e-9)
    assert r["torque_amplitude_Nm"] == pytest.approx(2 * ref.root_torque_amplitude_Nm, rel=1e-9)
    base = smartrotor.predict("mach", rpm=conf[2]["rpm"], excitation_hz=10, voltage_rms=95,
                              ac_bias=3, environment="vacuum", bearing=bearing)
    assert conf[2]["flap_amplitude_deg"] == pytest.approx(base.flap_amplitude_deg, rel=1e-9)
    assert conf[2]["mu"] == base.parameters["mu"] != mu


def test_configured_test_points_equal_predictions_csv(tmp_path):
    raw = tmp_path / "raw" / "vac"
    raw.mkdir(parents=True)
    (raw / "campaign.yaml").write_text(CAMPAIGN_YAML)
    tp = tmp_path / "test_points.csv"
    rows = _points()
    with open(tp, "w", newline="") as handle:
        w = csv.DictWriter(handle, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    predict_campaign(raw, tp, tmp_path / "predictions.csv")
    n = write_model_curves(raw, tp, None, tmp_path / "model_curves.csv", n_points=3)
    out = read_csv(tmp_path / "model_curves.csv")
    assert len(out) == n == 2 * (3 + 3)            # two series, configured only
    pred = {r["run_id"]: r for r in read_csv(tmp_path / "predictions.csv")}
    points = [r for r in out if r["kind"] == "test_point"]
    assert len(points) == 6
    for r in points:
        assert float(r["flap_amplitude_deg"]) == pytest.approx(
            float(pred[r["run_id"]]["flap_amplitude_deg"]), rel=1e-9)
        assert float(r["thrust_phase_deg"]) == pytest.approx(
            float(pred[r["run_id"]]["root_vertical_shear_phase_deg"]), abs=1e-9)
    assert float(points[0]["harmonic_per_rev"]) == pytest.approx(10 / (1001 / 60))


def test_point_count_is_checked():
    with pytest.raises(InputError, match="n_points"):
        model_curves(smartrotor.load_rotor("mach"), _points(), "vacuum_chamber", n_points=1)


def test_identified_test_points_equal_the_identified_columns_of_predictions_csv(tmp_path):
    raw = tmp_path / "raw" / "vac"
    raw.mkdir(parents=True)
    (raw / "campaign.yaml").write_text(CAMPAIGN_YAML)
    tp, ident = tmp_path / "test_points.csv", tmp_path / "identified.csv"
    for path, rows in ((tp, _points()), (ident, [r for r in IDENT if r["campaign"] == "vac"])):
        with open(path, "w", newline="") as handle:
            w = csv.DictWriter(handle, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    predict_campaign(raw, tp, tmp_path / "predictions.csv", identified=ident)
    write_model_curves(raw, tp, ident, tmp_path / "model_curves.csv", n_points=2)
    pred = {r["run_id"]: r for r in read_csv(tmp_path / "predictions.csv")}
    points = [r for r in read_csv(tmp_path / "model_curves.csv")
              if r["kind"] == "test_point" and r["curve"] == "identified"]
    assert len(points) == 6
    for r in points:
        p = pred[r["run_id"]]
        assert float(r["flap_amplitude_deg"]) == pytest.approx(
            float(p["flap_amplitude_identified_deg"]), rel=1e-9)
        assert float(r["mu"]) == pytest.approx(float(p["mu_identified"]), rel=1e-12)
