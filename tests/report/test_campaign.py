"""Per-campaign correlation page (smartrotor.report.campaign).

References: hand-made tables (join, relative error), and the pipeline's own outputs for the
small rig campaign of conftest.py — the page must show what ``model_curves.csv``,
``ringdowns.csv``, the record summaries and the rotor file say, in the form people read.
"""

import base64
import csv
import re

import pytest

from smartrotor.report.campaign import correlation_rows, write_campaign_page
from smartrotor.report.html import format_interval, identified_view


def _write(path, rows):
    with open(path, "w", newline="", encoding="utf8") as handle:
        w = csv.DictWriter(handle, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def test_rows_join_on_run_id_with_relative_errors():
    tp = [{"run_id": "a", "series": "s", "rpm": "900", "measured_rpm": "899", "excitation_hz": "15",
           "flap_amplitude_deg": "4.0", "flap_phase_deg": "-10", "thrust_amplitude_N": "",
           "status": "ok", "notes": "n1"},
          {"run_id": "b", "series": "s", "rpm": "600", "excitation_hz": "15",
           "flap_amplitude_deg": "", "status": "failed"}]
    pr = [{"run_id": "a", "flap_amplitude_deg": "4.2", "flap_phase_deg": "-11",
           "converged": "true", "stable": "true"}]
    a, b = correlation_rows(tp, pr)
    assert a["rpm"] == 899 and a["flap_err_pct"] == pytest.approx(5.0) and a["notes"] == "n1"
    assert a["thrust_err_pct"] is None and a["model_ok"] is True
    assert b["flap_err_pct"] is None and b["model_error"] == "no prediction"


def test_page_without_curves_or_records_still_works(tmp_path):
    processed = tmp_path / "processed" / "demo"
    processed.mkdir(parents=True)
    tp, pr = [], []
    for i, rpm in enumerate((300, 600, 900)):
        tp.append({"run_id": f"r{i}", "series": "rpm-sweep", "rpm": rpm, "excitation_hz": 15,
                   "voltage_rms": 95, "collective_deg": 0, "flap_amplitude_deg": 8 - 2 * i,
                   "flap_phase_deg": -10, "thrust_amplitude_N": 1 + i, "status": "ok",
                   "quality_flags": ""})
        pr.append({"run_id": f"r{i}", "flap_amplitude_deg": 8.1 - 2 * i, "flap_phase_deg": -11,
                   "thrust_amplitude_N": 1.1 + i, "converged": "true", "stable": "true",
                   "error": ""})
    _write(processed / "test_points.csv", tp)
    _write(processed / "predictions.csv", pr)
    page = tmp_path / "reports" / "demo.html"
    identified = [{"campaign": "demo", "parameter": "zeta", "value": 0.2, "ci_low": 0.19,
                   "ci_high": 0.21, "method": "m", "n": 3},
                  {"campaign": "other", "parameter": "zeta", "value": 0.987654,
                   "ci_low": 0.4, "ci_high": 0.6, "method": "m", "n": 3}]
    write_campaign_page(processed, page, identified)
    text = page.read_text(encoding="utf8")
    assert "r0" in text and "rpm-sweep" in text and "0.2" in text and "0.9877" not in text
    assert "No <code>model_curves.csv</code>" in text
    svg = tmp_path / "reports" / "figures" / "demo" / "series-1.svg"
    assert svg.read_bytes().startswith(b"<?xml")
    # self-contained: the figure is in the page itself
    src = re.search(r'<img src="data:image/svg\+xml;base64,([^"]+)"', text).group(1)
    assert base64.b64decode(src) == svg.read_bytes()
    assert [p.name for p in (tmp_path / "reports").rglob(".*tmp")] == []


@pytest.mark.parametrize("low, high, text", [
    (0.19, 0.21, "0.19 – 0.21"), (0.0, None, "no finite interval"),
    ("", "0.3", "no finite interval"), (0.0, float("inf"), "no finite interval"),
    (0.5, 0.4, "no finite interval")])
def test_interval_never_prints_a_missing_bound(low, high, text):
    assert format_interval(low, high) == text


def test_identified_values_for_people():
    v = identified_view({"parameter": "zeta", "value": "0.1966942205", "ci_low": "0.1961931866",
                         "ci_high": "0.1971952545", "method": "m", "n": "3"})
    assert (v["value"], v["interval"], v["status"]) == ("0.1967", "0.1962 – 0.1972",
                                                         "identified")
    assert "&zeta;" in v["symbol"]
    none = identified_view({"parameter": "mu_bearing", "value": "0.05", "ci_low": "0",
                            "ci_high": "", "method": "no interval"})
    assert none["status"] == "not identifiable" and none["interval"] == "no finite interval"
    wide = identified_view({"parameter": "mu_bearing", "value": "0.05", "ci_low": "0",
                            "ci_high": "0.9"})
    assert wide["status"] == "not identifiable"
    failed = identified_view({"parameter": "", "value": "", "method": "failed: bad rotor"})
    assert failed["status"] == "failed" and failed["value"] == ""


def _page(built_report, name):
    _, pages, _ = built_report
    return next(p for p in pages if p.name == name).read_text(encoding="utf8")


def test_rig_page_shows_everything(built_report):
    root, _, _ = built_report
    text = _page(built_report, "rig-small.html")
    # synthetic banner, dense curves at configured and identified parameters, per-rev axis
    assert 'id="synthetic"' in text and "Synthetic data" in text
    svg = (root / "reports" / "figures" / "rig-small" / "series-1.svg").read_text()
    assert "model, configured parameters" in svg and "model, identified parameters" in svg
    assert "per rev at 900 rpm" in svg and "model − test" in svg
    # ring-down detail and the zeta table from ringdowns.csv
    rd = (root / "reports" / "figures" / "rig-small" / "ringdown-1.svg").read_text()
    assert "drive cut detected" in rd and "blocks fitted" in rd and "noise limit" in rd
    rows = list(csv.DictReader(open(root / "processed" / "rig-small" / "ringdowns.csv")))
    assert f"{float(rows[0]['zeta_moving_block']):.4g}" in text
    # spectra (3 responses + 1 ring-down) with n/rev markers
    assert text.count('class="zoom"') == 4
    spec = (root / "reports" / "figures" / "rig-small" / "spectrum-1.svg").read_text()
    assert "1P" in spec and "drive 15 Hz" in spec
    # QC flag with its message; the failed record with its error
    assert 'id="failed"' in text and "gone.csv" in text and "file never written" in text
    # identified values: 4 significant digits; the mu row without an interval
    assert "no finite interval" in text and "not identifiable" in text
    assert not re.search(r">\s*0\s*&ndash;", text) and "0 – <" not in text
    # rotor table collapsed, with the file's units beside SI; provenance links
    assert "<details>" in text and "54 mil" in text and "0.001372" in text
    assert 'href="../processed/rig-small/test_points.csv"' in text
    assert 'href="../processed/rig-small/records/f1.h5"' in text
    digest = rows[0].get("run_id") and list(csv.DictReader(
        open(root / "processed" / "rig-small" / "predictions.csv")))[0]["rotor_sha256"]
    assert digest in text


def test_the_page_shows_what_each_point_gave_the_identification(built_report, tmp_path):
    """Reference: the rows of identification_points.csv, one table row each, escaped."""
    import shutil

    from smartrotor.report.campaign import write_campaign_page

    root, _, identified = built_report
    proc = tmp_path / "processed" / "rig-small"
    shutil.copytree(root / "processed" / "rig-small", proc)
    (proc / "identification_points.csv").write_text(
        "campaign,run_id,kind,series,parameter,used,exclusion,dlnA_dlnmu,residual_pct\n"
        "rig-small,f1,forced_response,s,mu_no_bearing,true,,-0.4321,0.012\n"
        "rig-small,f2,forced_response,s,mu_no_bearing,false,"
        "insensitive: |d ln A/d ln mu| = 0.001 < 0.02 <b>,-0.001,\n", encoding="utf8")
    page = write_campaign_page(proc, tmp_path / "reports" / "rig-small.html", identified,
                               campaign_dir=root / "raw" / "rig-small")
    html = page.read_text(encoding="utf8")
    assert "What each record gave the identification" in html and "(1 of 2 used)" in html
    assert "-0.432" in html and "insensitive: |d ln A/d ln mu| = 0.001 &lt; 0.02 &lt;b&gt;" in html


def test_records_of_rows_no_longer_in_the_run_sheet_are_not_listed(tmp_path):
    """A deleted run-sheet row leaves records/<run>.json behind; its record was still listed
    with its SHA-256 and HDF5 link (found by fuzzing).  Reference: the run sheet's rows
    (test_points.csv, ringdowns.csv)."""
    import json

    processed = tmp_path / "processed" / "demo"
    (processed / "records").mkdir(parents=True)
    _write(processed / "test_points.csv", [{
        "run_id": "r0", "series": "s", "rpm": 300, "excitation_hz": 15, "voltage_rms": 95,
        "collective_deg": 0, "flap_amplitude_deg": 8, "flap_phase_deg": -10,
        "thrust_amplitude_N": 1, "status": "ok", "quality_flags": ""}])
    for run_id, version in (("r0", "7.7.7"), ("gone", "9.9.9")):
        (processed / "records" / f"{run_id}.json").write_text(json.dumps({
            "run_id": run_id, "status": "ok", "raw_file": f"records/{run_id}-raw.csv",
            "raw_sha256": "ab" * 32, "software_version": version, "quality_flags": []}))
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page, [])
    text = page.read_text(encoding="utf8")
    assert "r0-raw.csv" in text and "7.7.7" in text
    assert "gone" not in text and "9.9.9" not in text


def test_figure_residual_is_the_tables_model_error():
    """One definition on the page: (model − test) / test [%], model − test [deg]."""
    from smartrotor.report.figures import _residual

    row = correlation_rows([{"run_id": "a", "flap_amplitude_deg": "4.0", "status": "ok"}],
                           [{"run_id": "a", "flap_amplitude_deg": "5.0"}])[0]
    assert _residual("amplitude", 4.0, 5.0) == pytest.approx(row["flap_err_pct"]) == 25.0
    assert _residual("phase", -10.0, -15.0) == pytest.approx(-5.0)
    assert _residual("phase", 175.0, -175.0) == pytest.approx(10.0)     # wrapped


def _demo_campaign(tmp_path, curve_error=""):
    processed = tmp_path / "processed" / "demo"
    processed.mkdir(parents=True)
    tp, pr, curves = [], [], []
    for i, hz in enumerate((10, 20, 30)):
        tp.append({"run_id": f"r{i}", "series": "f-sweep", "rpm": 0, "excitation_hz": hz,
                   "voltage_rms": 60, "flap_amplitude_deg": 5 + i, "flap_phase_deg": -10,
                   "status": "ok", "quality_flags": ""})
        pr.append({"run_id": f"r{i}", "flap_amplitude_deg": 5.1 + i, "flap_phase_deg": -11,
                   "converged": "true", "stable": "true", "error": ""})
    for curve in ("configured", "identified"):
        for hz in (10, 20, 30):
            curves.append({"series": "f-sweep", "curve": curve, "kind": "sweep",
                           "swept": "excitation_hz", "rpm": 0, "excitation_hz": hz,
                           "voltage_rms": 60, "ac_bias": 1, "collective_deg": 0,
                           "bearing": "false", "environment": "vacuum",
                           "flap_amplitude_deg": "" if curve_error else 5 + hz / 10,
                           "error": curve_error})
    _write(processed / "test_points.csv", tp)
    _write(processed / "predictions.csv", pr)
    _write(processed / "model_curves.csv", curves)
    return processed


def test_page_marks_the_identified_rows_the_model_uses(tmp_path):
    """Reference: smartrotor.pipeline.identified (ok, identifiable, narrowest interval)."""
    processed = _demo_campaign(tmp_path)
    rows = [{"campaign": "demo", "parameter": "zeta", "value": 0.21, "ci_low": 0.15,
             "ci_high": 0.27, "method": "loaded_ringdown_coulomb", "n": 2, "status": "ok",
             "identifiable": "true"},
            {"campaign": "demo", "parameter": "zeta", "value": 0.1978, "ci_low": 0.192,
             "ci_high": 0.2035, "method": "bench_ringdown_moving_block", "n": 3,
             "status": "ok", "identifiable": "true"}]
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page, rows)
    text = page.read_text(encoding="utf8")
    used = re.findall(r'<tr class="used">(.*?)</tr>', text, re.S)
    assert len(used) == 1 and "bench_ringdown_moving_block" in used[0]
    assert "uses\n&zeta; = 0.1978 (bench_ringdown_moving_block)" in text
    assert "Model curves at 60 V rms, ac bias 1, collective 0°, no thrust bearing, vacuum." \
        in text


def test_a_series_whose_model_curve_was_refused_says_why(tmp_path):
    processed = _demo_campaign(tmp_path, curve_error="voltage beyond the depoling limit")
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page, [])
    text = page.read_text(encoding="utf8")
    assert ("No configured model curve: the model refused every condition: voltage beyond "
            "the depoling limit.") in text
    assert "(dashed)" not in text                  # nothing identified: no dashed curve named


def test_unconverged_predictions_are_marked_and_not_averaged(tmp_path):
    """Found in review: model_ok was computed and never used; a bad prediction counted in the
    median/largest model error like a good one."""
    processed = _demo_campaign(tmp_path)
    rows = list(csv.DictReader(open(processed / "predictions.csv", encoding="utf8")))
    rows[2].update(flap_amplitude_deg="70.0", converged="false")
    _write(processed / "predictions.csv", rows)
    _write(processed / "ringdowns.csv", [
        {"run_id": "rdl", "series": "loaded", "rpm": "450", "status": "ok",
         "frequency_hz": "75", "zeta_moving_block": "0.3168", "zeta_std_bootstrap": "0.005",
         "zeta_cross_check": "0.2543", "zeta_coulomb": "0.211",
         "friction_amplitude_deg": "0.5", "noise_deg": "0.01"}])
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page, [])
    text = page.read_text(encoding="utf8")
    # r0, r1 agree to 2 % and 1.67 %: the third (+1067 %) is left out of the summary
    assert "largest 2 %" in text and "1 more whose prediction did not converge" in text
    assert "70&dagger;" in text
    assert "0.3168*" in text and "biased by the hinge friction" in text


def test_a_drive_on_a_rotor_harmonic_is_one_marker():
    """Found in review: '3P' and 'drive 45 Hz' overprinted on the spectrum."""
    from smartrotor.report.records import markers

    mk = markers(900.0, 45.0)
    assert [m["label"] for m in mk if m["kind"] == "drive"] == ["drive 45 Hz (3P)"]
    assert "3P" not in [m["label"] for m in mk] and len(mk) == 10
    assert len(markers(900.0, 46.0)) == 11           # between harmonics: both kept
