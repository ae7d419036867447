"""End to end on the synthetic sensor model: known flap/hub-load amplitudes and phases, ζ.

Reference: the sensor model's inputs (smartrotor.rig.sensors): flap amplitude
``synthetic_amplitude_deg(rpm, f)`` at −30° to the drive, thrust 2.67 N at +28.65° (0.5 rad),
flap moment 0.4 N·m at −17.19°, torque 0.02 N·m at 57.30°, ring-downs ζ = 0.2.
"""

import csv
import hashlib

import numpy as np
import pytest

from smartrotor import __version__
from smartrotor.pipeline.ingest import aggregate_campaign, process_run
from smartrotor.records.store import read_record_h5
from smartrotor.rig.sensors import synthetic_amplitude_deg


def _all(campaign, out):
    for run_id in ("r900-4rev", "r900-1rev", "r2000-10hz", "rd1", "rd2"):
        process_run(campaign, run_id, out / f"{run_id}.h5", out / f"{run_id}.json")
    return aggregate_campaign(campaign, out, out / "test_points.csv", out / "ringdowns.csv")


def _rows(path):
    with open(path, newline="") as f:
        return {r["run_id"]: r for r in csv.DictReader(f)}


def test_test_points_recover_sensor_model_truth(campaign, tmp_path):
    assert _all(campaign, tmp_path) == (3, 2)
    rows = _rows(tmp_path / "test_points.csv")
    for run_id, rpm, f in (("r900-4rev", 900, 60.0), ("r900-1rev", 900, 15.0),
                           ("r2000-10hz", 2000, 10.0)):
        r = rows[run_id]
        assert r["status"] == "ok" and r["quality_flags"] == ""
        assert float(r["measured_rpm"]) == pytest.approx(rpm, rel=1e-3)
        assert float(r["flap_amplitude_deg"]) == pytest.approx(synthetic_amplitude_deg(rpm, f),
                                                               rel=0.01)
        assert float(r["flap_phase_deg"]) == pytest.approx(-30.0, abs=0.5)
        assert float(r["thrust_amplitude_N"]) == pytest.approx(2.67, rel=0.01)
        assert float(r["thrust_phase_deg"]) == pytest.approx(np.degrees(0.5), abs=1.0)
        assert float(r["thrust_mean_N"]) == pytest.approx(26.68, rel=0.01)
        assert float(r["flap_moment_amplitude_Nm"]) == pytest.approx(0.4, rel=0.02)
        assert float(r["torque_amplitude_Nm"]) == pytest.approx(0.02, rel=0.1)
    assert rows["r900-4rev"]["excitation_harmonic"] == "4"
    assert rows["r2000-10hz"]["excitation_harmonic"] == ""


def test_ringdowns_csv(campaign, tmp_path):
    _all(campaign, tmp_path)
    rows = _rows(tmp_path / "ringdowns.csv")
    for r in rows.values():
        assert float(r["zeta_moving_block"]) == pytest.approx(0.2, rel=0.10)
        assert float(r["zeta_cross_check"]) == pytest.approx(float(r["zeta_moving_block"]),
                                                             rel=0.15)
        assert float(r["frequency_hz"]) == pytest.approx(70.0 * np.sqrt(1 - 0.04), rel=0.02)
        assert r["cross_check_method"] == "matrix_pencil"
        assert int(r["n_group"]) == 2 and float(r["zeta_group_std"]) >= 0


def test_h5_provenance_and_si_units(campaign, tmp_path):
    process_run(campaign, "r900-4rev", tmp_path / "a.h5", tmp_path / "a.json")
    channels, attrs = read_record_h5(tmp_path / "a.h5")
    raw = (campaign / "records" / "a.tdms").read_bytes()
    assert attrs["raw_sha256"] == hashlib.sha256(raw).hexdigest()
    assert attrs["raw_file"] == "records/a.tdms"
    assert attrs["software_version"] == __version__
    assert attrs["status"] == "ok" and bool(attrs["synthetic"])
    units = {k: u for k, (_, u) in channels.items()}
    assert units == {"flap": "radian", "once_per_rev": "V", "drive": "V", "thrust": "N",
                     "flap_moment": "N*m", "torque": "N*m"}
    flap = channels["flap"][0]
    assert np.ptp(flap) / 2 == pytest.approx(np.radians(synthetic_amplitude_deg(900, 60)),
                                             rel=0.1)
    assert list(tmp_path.glob(".*tmp")) == []  # atomic writes leave no temp files


def test_failed_and_duplicate_rows_still_reported(campaign, tmp_path):
    p = campaign / "runsheet.csv"
    lines = p.read_text().splitlines()
    p.write_text("\n".join(lines + [lines[1]]) + "\n")  # a duplicated run_id
    (campaign / "records" / "c.csv").write_text("garbage\n")
    _all(campaign, tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "test_points.csv", newline="")))
    assert len(rows) == 4
    bad = [r for r in rows if r["status"] != "ok"]
    assert {r["run_id"] for r in bad} == {"r2000-10hz", "r900-4rev"}
    assert any("duplicate_run_id" in r["quality_flags"] for r in bad)


def test_repeated_rows_fail_with_their_own_line_and_no_numbers(campaign, tmp_path):
    """Comment and blank lines count: the error names the row's real line in the run sheet."""
    p = campaign / "runsheet.csv"
    lines = p.read_text().splitlines()
    again = lines[1].replace("r900-4rev", "same-file", 1)
    p.write_text("\n".join([lines[0], "# a comment", "", *lines[1:], again, lines[2]]) + "\n")
    # a summary of the repeated file's run (written when it still had a job) is not used
    process_run(campaign, "same-file", tmp_path / "same-file.h5", tmp_path / "same-file.json")
    _all(campaign, tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "test_points.csv", newline="")))
    by_line = {r["run_id"]: r for r in rows[3:]}
    assert by_line["same-file"]["status"] == "failed"
    assert "line 9" in by_line["same-file"]["error"] and "line 4" in by_line["same-file"]["error"]
    assert by_line["same-file"]["flap_amplitude_deg"] == ""
    assert "duplicate_file" in by_line["same-file"]["quality_flags"]
    repeated = rows[-1]
    assert repeated["status"] == "failed" and "line 10" in repeated["error"]
    assert repeated["flap_amplitude_deg"] == ""


@pytest.mark.parametrize("extra, flagged", [
    ("none", False), ("hum", True), ("second_mode", True), ("drive_left_on", True)])
def test_a_bench_ringdown_that_is_not_one_damped_mode_is_flagged(extra, flagged):
    """Found by fuzzing: ζ 35-50 % off, status ok, usable. Reference: the signal's own ζ = 0.02
    and 20 Hz; the matrix pencil (several exponentials) keeps the dominant mode."""
    from smartrotor.pipeline.ingest import analyse_ringdown
    from smartrotor.records.quality import identification_use

    fs, tc, z, f = 1000.0, 0.3, 0.02, 20.0
    t = np.arange(int(4 * fs)) / fs
    sig = z * 2 * np.pi * f / np.sqrt(1 - z * z)
    env = np.where(t < tc, 1.0, np.exp(-sig * (t - tc)))
    flap = env * np.cos(2 * np.pi * f * t)
    drive = np.where(t < tc, np.sin(2 * np.pi * f * t), 0.0)
    if extra == "hum":
        flap = flap + 0.02 * np.sin(2 * np.pi * 50.0 * t)
    elif extra == "second_mode":
        flap = flap + 0.8 * env * np.cos(2 * np.pi * 20.5 * t)
    elif extra == "drive_left_on":      # the drive falls to 15 % of its level, not to 0
        flap = flap + np.where(t < tc, 0.0, 0.05 * np.sin(2 * np.pi * f * t))
        drive = np.where(t < tc, drive, 0.15 * np.sin(2 * np.pi * f * t))
    flap = flap + np.random.default_rng(1).normal(0, 2e-3, t.size)
    res, flags = analyse_ringdown({"flap": flap, "drive": drive}, fs, {"rpm": 0},
                                  labels={"flap": "Hall"})
    codes = [fl.code for fl in flags]
    assert ("ringdown_not_single_mode" in codes) is flagged, (codes, res["zeta_moving_block"])
    if flagged:
        assert identification_use("ok", flags)[0] is False
    else:
        assert res["zeta_moving_block"] == pytest.approx(z, rel=0.05)


def test_an_optional_load_channel_too_broken_to_analyse_does_not_fail_the_flap():
    """Found by fuzzing: a thrust channel NaN after 40 ms failed the record with an error
    naming the flap channel. Reference: the flap tone of the record (2 deg at 10 Hz)."""
    from smartrotor.pipeline.ingest import analyse_response

    fs = 1000.0
    t = np.arange(4000) / fs
    thrust = 20 + np.sin(2 * np.pi * 10 * t)
    thrust[40:] = np.nan
    ch = {"flap": np.radians(2.0) * np.sin(2 * np.pi * 10 * t + 0.3),
          "drive": 50 * np.sin(2 * np.pi * 10 * t), "thrust": thrust}
    res, flags = analyse_response(ch, fs, 0.0, {"rpm": 0, "excitation_hz": 10}, 5,
                                  {"flap": "Hall", "drive": "Drive", "thrust": "Thr"})
    assert res["flap_amplitude_deg"] == pytest.approx(2.0, rel=1e-6)
    assert "thrust_amplitude_N" not in res
    bad = [f for f in flags if f.channel == "Thr"]
    assert bad and not bad[0].fatal and "not analysed" in bad[0].message


@pytest.mark.parametrize("resample", [False, True])
def test_a_ringdowns_pulse_channel_at_its_own_rate_does_not_fail_it(campaign, tmp_path,
                                                                    resample):
    """Found in review: with the 1/rev read beside the flap, a ring-down whose stopped 1/rev
    line was logged at twice the rate failed (mixed rates; with resample: the flap resampled).
    Reference: the same record without the pulse channel (ok, the same ζ)."""
    from record_cases import channels, edit, run

    from smartrotor.records.registry import read_record
    from smartrotor.records.writers import write_tdms

    path = campaign / "records" / "rd2.tdms"
    before = run(campaign, tmp_path / "a", "rd2")
    rec = read_record(path)
    units = {k.rsplit("/", 1)[-1]: u for k, u in rec.units.items()}
    ch, fs = channels(path)
    path.unlink()
    ch["OncePerRev"] = np.zeros(2 * len(ch["Hall"]))
    units["OncePerRev"] = "V"
    write_tdms(path, ch, fs, units, rates={"OncePerRev": 2 * fs})
    if resample:
        edit(campaign / "campaign.yaml", "min_revolutions: 5\n",
             "min_revolutions: 5\nresample: true\n")
    after = run(campaign, tmp_path / "b", "rd2")
    assert after["status"] == "ok", after["error"]
    assert [f["code"] for f in after["quality_flags"]] == []
    assert after["results"]["zeta_moving_block"] == before["results"]["zeta_moving_block"]


@pytest.mark.parametrize("fs, zeta, noise", [(1000.0, 0.001, 0.002), (1000.0, 0.02, 0.1),
                                             (2000.0, 0.2, 0.02)])
def test_clean_bench_ringdowns_are_not_flagged(fs, zeta, noise):
    """Found in review: a long, lightly damped decay made the undecimated-filter pencil alias
    (18.8 Hz for 40 Hz) and a clean record was excluded; a noisy one (SNR 10) was flagged in 5
    of 20 seeds. Reference: one damped mode, ζ and 40 Hz as built."""
    from smartrotor.pipeline.ingest import analyse_ringdown

    fn, t_drive = 40.0, 0.5
    t_free = min(max(5.0 / (zeta * 2 * np.pi * fn), 10 / fn), 30.0)
    wn = 2 * np.pi * fn
    wd = wn * np.sqrt(1 - zeta**2)
    t = np.arange(int(fs * (t_drive + t_free))) / fs
    tf = t - t_drive
    y = np.where(t < t_drive, np.sin(wd * t), np.exp(-zeta * wn * tf) * np.sin(wd * t))
    drive = 10 * np.where(t < t_drive, np.sin(wd * t), 0.0)
    for seed in range(1 if zeta < 0.01 else 4):        # (a 20 s decay: one seed)
        flap = y + np.random.default_rng(seed).normal(0, noise, t.size)
        res, flags = analyse_ringdown({"flap": flap, "drive": drive}, fs, {"rpm": 0})
        assert not flags, [f.message for f in flags]
    if noise < 0.01:
        assert res["cross_check_frequency_hz"] == pytest.approx(wd / 2 / np.pi, rel=1e-3)


def test_unreadable_or_older_layout_summary_is_a_failed_row_naming_the_file(campaign, tmp_path):
    """A truncated record summary was a JSONDecodeError, one without ``status`` (an older
    layout) a KeyError: the campaign's tables job died instead of listing the record."""
    _all(campaign, tmp_path)
    (tmp_path / "r900-4rev.json").write_text('{"run_id": "r900-4rev", "sta')
    (tmp_path / "rd1.json").write_text('{"run_id": "rd1", "flap_amplitude": 3}')
    assert aggregate_campaign(campaign, tmp_path, tmp_path / "tp.csv", tmp_path / "rd.csv") \
        == (3, 2)
    tp, rd = _rows(tmp_path / "tp.csv"), _rows(tmp_path / "rd.csv")
    for row, name, why in ((tp["r900-4rev"], "r900-4rev.json", "unreadable"),
                           (rd["rd1"], "rd1.json", "not a record summary of this layout")):
        assert row["status"] == "failed" and row["usable_for_identification"] == "false"
        assert name in row["error"] and why in row["error"]
    assert tp["r900-1rev"]["status"] == "ok" and rd["rd2"]["status"] == "ok"


def test_identical_copy_under_another_run_id_is_a_failed_row(campaign, tmp_path):
    """A copy (or hard link) of a record under a second run id is one record, not two test
    points: the later row fails as duplicate_record, without numbers, out of identification."""
    p = campaign / "runsheet.csv"
    lines = p.read_text().splitlines()
    first = lines[1]
    run0, rest = first.split(",", 1)
    file0 = rest.split(",", 1)[0]
    copy = file0.replace("records/", "records/copy-")
    (campaign / copy).write_bytes((campaign / file0).read_bytes())
    p.write_text("\n".join([*lines, f"copy-{run0},{rest}".replace(file0, copy, 1)]) + "\n")
    _all(campaign, tmp_path)
    process_run(campaign, f"copy-{run0}", tmp_path / "c.h5", tmp_path / f"copy-{run0}.json")
    aggregate_campaign(campaign, tmp_path, tmp_path / "test_points.csv",
                       tmp_path / "ringdowns.csv")
    rows = _rows(tmp_path / "test_points.csv")
    assert rows[run0]["status"] == "ok" and rows[run0]["flap_amplitude_deg"] != ""
    dup = rows[f"copy-{run0}"]
    assert dup["status"] == "failed" and dup["usable_for_identification"] == "false"
    assert dup["exclusion_reason"] == "duplicate_record" and dup["flap_amplitude_deg"] == ""
    assert f"run {run0!r}" in dup["error"] and "line 2" in dup["error"]


def _row(campaign, run_id):
    from smartrotor.records.campaign import list_runs

    return list_runs(campaign)[run_id]


def test_record_file_changed_since_the_run_was_planned_is_a_failed_record(campaign, tmp_path):
    """A record still being copied in when its job runs (its size or time differs from the
    stamp Snakemake planned with) is a failed record, never an ok one from part of the data;
    with the stamp unchanged the record is ok."""
    from smartrotor.pipeline.campaigns import record_stamp

    row = _row(campaign, "r900-4rev")
    raw = campaign / row["file"]
    data = raw.read_bytes()
    raw.write_bytes(data[: len(data) // 2])
    planned = record_stamp(campaign, row)
    raw.write_bytes(data[: 3 * len(data) // 4])          # the copy went on
    s = process_run(campaign, "r900-4rev", tmp_path / "a.h5", tmp_path / "a.json", row=row,
                    planned_stamp=planned)
    assert s["status"] == "failed" and "file_changed" in s["error"]
    assert "after this run planned" in s["error"] and s["results"] == {}
    assert s["usable_for_identification"] is False
    raw.write_bytes(data)
    s = process_run(campaign, "r900-4rev", tmp_path / "a.h5", tmp_path / "a.json", row=row,
                    planned_stamp=record_stamp(campaign, row))
    assert s["status"] == "ok", s["error"]
    # the same files named by another path string (the job's folder given absolutely, or
    # relative to another working directory): their sizes and times are what is compared
    other = record_stamp(campaign.resolve() / ".." / campaign.name, row)
    assert other != record_stamp(campaign, row)
    s = process_run(campaign, "r900-4rev", tmp_path / "a.h5", tmp_path / "a.json", row=row,
                    planned_stamp=other)
    assert s["status"] == "ok", s["error"]


def test_record_file_growing_while_read_is_a_failed_record(campaign, tmp_path, monkeypatch):
    """The file grows between the stat before the read and the one after (a copy landing
    during the job): failed, even without a planned stamp (the command-line path)."""
    import smartrotor.pipeline.ingest as ingest

    row = _row(campaign, "r900-4rev")
    raw = campaign / row["file"]
    real = ingest.read_record

    def read_then_grow(path):
        rec = real(path)
        with open(raw, "ab") as f:
            f.write(b"\0" * 16)
        return rec

    monkeypatch.setattr(ingest, "read_record", read_then_grow)
    s = process_run(campaign, "r900-4rev", tmp_path / "a.h5", tmp_path / "a.json", row=row)
    assert s["status"] == "failed" and "while it was being read" in s["error"]
