"""The issue-16 matrix through the per-record pipeline: each case gives the right number or a
clear fatal error naming the file, never a wrong number with status ok.

References: the sensor model's inputs (smartrotor.rig.sensors: flap amplitude
``synthetic_amplitude_deg``, 134.35 V = √2·95 V drive), closed-form calibrations, and the
run-sheet values the records were written for.
"""

import numpy as np
import pytest
from record_cases import channels as _channels
from record_cases import edit as _edit
from record_cases import failed as _failed
from record_cases import run as _run

from smartrotor.records.registry import read_record
from smartrotor.records.writers import write_csv, write_lvm, write_tdms
from smartrotor.rig.sensors import synthetic_amplitude_deg, write_record


def _codes(s):
    return [f["code"] for f in s["quality_flags"]]




def test_unmapped_channels_at_other_rates_are_listed_not_judged(campaign, tmp_path):
    """Extra groups at 40 Hz and 0.8 Hz beside the mapped 1 kHz channels (once: median rate)."""
    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    extra = {"Slow/Temperature": np.linspace(20, 21, 80), "Slower/Pressure": np.ones(2)}
    path.unlink()
    write_tdms(path, {**ch, **extra}, fs, {k: "V" for k in ch} | {"Bal1": "mV", "Bal2": "mV",
                                                                 "Bal3": "mV"},
               rates={"Slow/Temperature": 40.0, "Slower/Pressure": 0.8})
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok", s["error"]
    assert _codes(s) == []
    assert s["unmapped_channels"] == ["Slow/Temperature", "Slower/Pressure"]
    assert s["sample_rate_hz"] == fs
    assert s["results"]["measured_rpm"] == pytest.approx(900, rel=1e-3)


def test_mapped_channels_at_different_rates_refused_or_resampled(campaign, tmp_path):
    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    path.unlink()
    slow = {**ch, "Bal3": ch["Bal3"][::2]}
    write_tdms(path, slow, fs, {"Bal1": "mV", "Bal2": "mV", "Bal3": "mV", "Hall": "V",
                                "OncePerRev": "V", "Drive": "V"}, rates={"Bal3": fs / 2})
    s = _run(campaign, tmp_path, "r900-4rev")
    _failed(s, "a.tdms", "different rates", "'Rotor/Bal3' 500 Hz", "resample")
    _edit(campaign / "campaign.yaml", "min_revolutions: 5\n",
          "min_revolutions: 5\nresample: true\n")
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok", s["error"]
    assert s["results"]["torque_amplitude_Nm"] == pytest.approx(0.02, rel=0.15)


def test_non_monotonic_hall_calibration_is_fatal(campaign, tmp_path):
    _edit(campaign / "campaign.yaml", "polynomial: [-20.0, 7.6, 0.08]",
          "polynomial: [-20.0, 7.6, -1.5]")
    s = _run(campaign, tmp_path, "r900-4rev")
    _failed(s, "a.tdms", "calibration_not_monotonic", "'Rotor/Hall'", "2.533")
    rd = _run(campaign, tmp_path, "rd1")
    _failed(rd, "rd1.csv", "calibration_not_monotonic")


@pytest.mark.parametrize("header,scale,match", [
    ("time [ms]", 1.0, "factor 1000"),   # values in seconds, header says ms
    ("time [s]", 1e3, "factor 1000"),    # values in ms, header says s
])
def test_wrong_time_unit_is_fatal(campaign, tmp_path, header, scale, match):
    path = campaign / "records" / "c.csv"
    ch, fs = _channels(path)
    path.unlink()
    write_csv(path, ch, fs, {"Bal1": "mV", "Bal2": "mV", "Bal3": "mV"}, decimals=6,
              time_header=header, time_scale=scale)
    s = _run(campaign, tmp_path, "r2000-10hz")
    _failed(s, "c.csv", "sample_rate_mismatch", match)


def test_wrong_time_unit_without_any_rate_fails_on_rpm(campaign, tmp_path):
    _edit(campaign / "campaign.yaml", "sample_rate_hz: 1000.0\n", "")
    path = campaign / "records" / "c.csv"
    ch, fs = _channels(path)
    path.unlink()
    write_csv(path, ch, fs, time_header="time [ms]")
    s = _run(campaign, tmp_path, "r2000-10hz")
    _failed(s, "c.csv", "rpm_mismatch")


def test_campaign_rate_off_by_100_is_fatal(campaign, tmp_path):
    _edit(campaign / "campaign.yaml", "sample_rate_hz: 1000.0", "sample_rate_hz: 100000.0")
    s = _run(campaign, tmp_path, "r900-1rev")
    _failed(s, "b.lvm", "sample_rate_mismatch", "1000 Hz", "100000 Hz")


def test_per_record_rate_column(campaign, tmp_path):
    """A 10 kHz ring-down beside 1 kHz responses: the row's sample_rate_hz, not the campaign's."""
    from smartrotor.rig.sensors import ringdown_channels

    path = campaign / "records" / "rd1.csv"
    path.unlink()
    fast = ringdown_channels(10_000.0, 0.6, np.random.default_rng(5), 0.2, 70.0)
    write_record(path, fast, 10_000.0)
    s = _run(campaign, tmp_path, "rd1")
    _failed(s, "rd1.csv", "sample_rate_mismatch", "10000 Hz", "campaign.yaml")
    sheet = campaign / "runsheet.csv"
    lines = sheet.read_text().splitlines()
    lines[0] += ",sample_rate_hz"
    lines[1:] = [ln + ("," + ("10000" if ln.startswith("rd1,") else "")) for ln in lines[1:]]
    sheet.write_text("\n".join(lines) + "\n")
    s = _run(campaign, tmp_path, "rd1")
    assert s["status"] == "ok", s["error"]
    assert s["sample_rate_hz"] == pytest.approx(10_000.0)
    assert s["results"]["zeta_moving_block"] == pytest.approx(0.2, rel=0.1)


def test_clipped_point_stays_but_is_excluded_from_identification(campaign, tmp_path):
    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    path.unlink()
    h = ch["Hall"].copy()
    h[::50] = 10.0  # 2 % of samples at the +10 V rail
    write_record(path, {**ch, "Hall": h}, fs)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok" and "clipping" in _codes(s)
    assert s["usable_for_identification"] is False
    assert "clipping" in s["exclusion_reason"] and "Hall" in s["exclusion_reason"]


def test_csv_time_s_and_truncated_last_line(campaign, tmp_path):
    path = campaign / "records" / "c.csv"
    ch, fs = _channels(path)
    path.unlink()
    write_csv(path, ch, fs, {"Bal1": "mV", "Bal2": "mV", "Bal3": "mV"}, time_header="time_s")
    s = _run(campaign, tmp_path, "r2000-10hz")
    assert s["status"] == "ok", s["error"]
    text = path.read_bytes()
    path.write_bytes(text[: len(text) - 9])  # cut inside the last line
    s = _run(campaign, tmp_path, "r2000-10hz")
    assert s["status"] == "ok" and "truncated_last_line" in _codes(s)
    n = int(round(2.0 * fs))
    assert read_record(path).n_samples == n - 1  # the cut row is dropped, not read


def test_lvm_multi_x_columns_cp1252_and_unit_override(campaign, tmp_path):
    path = campaign / "records" / "b.lvm"
    ch, fs = _channels(path)
    path.unlink()
    units = {"Hall": "Volts", "OncePerRev": "Volts", "Drive": "Volts", "Bal1": "mV",
             "Bal2": "mV", "Bal3": "Newtons"}  # a wrong label the campaign overrides
    write_lvm(path, ch, fs, units, decimals=6, x_columns="Multi", encoding="cp1252",
              decimal_separator=",")
    s = _run(campaign, tmp_path, "r900-1rev")
    _failed(s, "b.lvm", "balance", "'Newtons'", "mV")
    _edit(campaign / "campaign.yaml", "channels:\n", "units:\n  Bal3: mV\nchannels:\n")
    s = _run(campaign, tmp_path, "r900-1rev")
    assert s["status"] == "ok", s["error"]
    assert s["results"]["flap_amplitude_deg"] == pytest.approx(
        synthetic_amplitude_deg(900, 15.0), rel=0.01)
    assert s["results"]["thrust_amplitude_N"] == pytest.approx(2.67, rel=0.01)


def test_rpm_and_drive_frequency_beyond_tolerance_are_fatal(campaign, tmp_path):
    sheet = campaign / "runsheet.csv"
    _edit(sheet, "r900-4rev,records/a.tdms,response,f,900,60,",
          "r900-4rev,records/a.tdms,response,f,910,60.8,")
    s = _run(campaign, tmp_path, "r900-4rev")  # 1.1 % and 1.3 %: warnings
    assert s["status"] == "ok" and set(_codes(s)) == {"drive_frequency_mismatch"}
    _edit(sheet, ",910,60.8,", ",950,60,")
    s = _run(campaign, tmp_path, "r900-4rev")  # 5.6 % off
    _failed(s, "a.tdms", "rpm_mismatch", "950")
    _edit(sheet, ",950,60,", ",900,66,")
    s = _run(campaign, tmp_path, "r900-4rev")
    _failed(s, "a.tdms", "drive_frequency_mismatch", "66")


def test_voltage_rms_cross_check(campaign, tmp_path):
    _edit(campaign / "runsheet.csv", "r900-4rev,records/a.tdms,response,f,900,60,95,",
          "r900-4rev,records/a.tdms,response,f,900,60,120,")
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok" and "voltage_mismatch" in _codes(s)
    assert s["usable_for_identification"] is False
    assert s["results"]["drive_amplitude_V"] == pytest.approx(np.sqrt(2) * 95, rel=0.01)


def test_ac_bias_reference_channel_and_s1_amplitude(campaign, tmp_path):
    """drive_s1/drive_s2 of the ac-bias circuit (N = 3): S1's fundamental is √2·V·(N+1)/2."""
    from smartrotor.physics.structure.drive import ac_bias_signals

    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    t = np.arange(ch["Hall"].size) / fs
    s1, s2 = ac_bias_signals(t, 95.0, 3.0, 60.0)
    ch = {**{k: v for k, v in ch.items() if k != "Drive"}, "S1": s1 / 100, "S2": s2 / 100}
    path.unlink()
    write_record(path, ch, fs)
    y = campaign / "campaign.yaml"
    _edit(y, "  Drive: drive\n", "  S1: drive_s1\n  S2: drive_s2\n")
    _edit(y, "  drive:\n    gain: 100.0", "  drive_s1:\n    gain: 100.0")
    _edit(y, "channels:\n", "phase_reference: drive_s1\nchannels:\n")
    _edit(campaign / "runsheet.csv", "r900-4rev,records/a.tdms,response,f,900,60,95,1,",
          "r900-4rev,records/a.tdms,response,f,900,60,95,3,")
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok", s["error"]
    assert s["results"]["phase_reference"] == "drive_s1"
    assert s["results"]["drive_amplitude_V"] == pytest.approx(np.sqrt(2) * 95 * 2, rel=0.01)
    assert "voltage_mismatch" not in _codes(s)


def test_pressure_column_and_ringdown_without_bearing(campaign, tmp_path):
    from smartrotor.pipeline.ingest import aggregate_campaign

    sheet = campaign / "runsheet.csv"
    lines = sheet.read_text().splitlines()
    lines[0] += ",pressure_mbar"
    lines[1:] = [ln + ",2.5" for ln in lines[1:]]
    text = "\n".join(lines) + "\n"
    text = text.replace(",0,false,synthetic: zeta", ",0,,synthetic: zeta")  # bearing blank
    sheet.write_text(text)
    for run_id in ("r900-4rev", "rd1", "rd2"):
        assert _run(campaign, tmp_path, run_id)["status"] == "ok"
    aggregate_campaign(campaign, tmp_path, tmp_path / "tp.csv", tmp_path / "rd.csv")
    import csv

    rd = list(csv.DictReader(open(tmp_path / "rd.csv")))
    assert {r["pressure_mbar"] for r in rd} == {"2.5"} and {r["bearing"] for r in rd} == {""}
    tp = {r["run_id"]: r for r in csv.DictReader(open(tmp_path / "tp.csv"))}
    assert tp["r900-4rev"]["usable_for_identification"] == "true"
    assert tp["r900-1rev"]["usable_for_identification"] == "false"  # not processed here
    _edit(sheet, "r900-4rev,records/a.tdms,response,f,900,60,95,1,0,false",
          "r900-4rev,records/a.tdms,response,f,900,60,95,1,0,")
    _failed(_run(campaign, tmp_path, "r900-4rev"), "bearing")


def test_no_once_per_rev_mapped_is_a_clear_error(campaign, tmp_path):
    _edit(campaign / "campaign.yaml", "  OncePerRev: once_per_rev\n", "")
    s = _run(campaign, tmp_path, "r900-4rev")
    _failed(s, "a.tdms", "missing_channel", "once_per_rev")
    assert "internal error" not in s["error"]


def test_messages_name_the_file(campaign, tmp_path):
    path = campaign / "records" / "rd1.csv"
    ch, fs = _channels(path)
    path.unlink()
    write_record(path, {k: v[:40] for k, v in ch.items()}, fs)  # 40 ms: no free decay
    s = _run(campaign, tmp_path, "rd1")
    _failed(s, "rd1.csv", "'Hall'")
    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    path.unlink()
    write_tdms(path, ch, fs, {k: "Volts" for k in ch})  # bridges in V where mV expected: fine
    write_tdms(path, ch, fs, {**{k: "Volts" for k in ch}, "Hall": "Newtons"})
    s = _run(campaign, tmp_path, "r900-4rev")
    _failed(s, "a.tdms", "'flap'", "'Newtons'")


def test_record_path_must_stay_in_the_campaign(campaign, tmp_path):
    outside = tmp_path / "elsewhere.csv"
    outside.write_text((campaign / "records" / "c.csv").read_text())
    (campaign / "records" / "link.csv").symlink_to(outside)
    for bad, match in (("../elsewhere.csv", "'..'"), (str(outside), "absolute"),
                       ("records/link.csv", "outside the campaign")):
        _edit(campaign / "runsheet.csv", "r2000-10hz,records/c.csv,", f"r2000-10hz,{bad},")
        s = _run(campaign, tmp_path, "r2000-10hz")
        _failed(s, "runsheet.csv", match)
        _edit(campaign / "runsheet.csv", f"r2000-10hz,{bad},", "r2000-10hz,records/c.csv,")
