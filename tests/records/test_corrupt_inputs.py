"""Corrupt and contradictory inputs found by fuzzing the ingest (session 11): each now fails its
record (or campaign file) with a message naming the file and channel, where before it passed a
wrong number as ok or raised a traceback.

References: the sensor model's inputs (smartrotor.rig.sensors: the flap amplitude, the √2·95 V
drive, the 1/rev train at the run sheet's rpm, the ring-down's ζ = 0.2), the campaign's declared
ADC range (±10 V), and the run-sheet values the records were written for.
"""

import csv

import numpy as np
import pytest
from record_cases import channels as _channels
from record_cases import edit as _edit
from record_cases import failed
from record_cases import run as _run

from smartrotor.records.campaign import read_runsheet, runsheet_problems
from smartrotor.records.registry import read_record
from smartrotor.rig.sensors import write_record


def _rewrite(path, **changes):
    ch, fs = _channels(path)
    path.unlink()
    write_record(path, {**ch, **changes}, fs)
    return ch


def _failed(s, *words):
    failed(s, *words)
    assert "internal error" not in s["error"], s["error"]


def test_samples_beyond_the_adc_rails_fail_the_record(campaign, tmp_path):
    # four samples of 1e6 V in a ±10 V Hall channel gave a flap amplitude of 3.4e8 deg, ok;
    # one 50 V sample moved the flap phase by 7 deg
    path = campaign / "records" / "c.csv"
    ch, _ = _channels(path)
    for value, n in ((1e6, 4), (50.0, 1)):
        hall = ch["Hall"].copy()
        hall[1000:1000 + n] = value
        path.unlink()
        write_record(path, {**ch, "Hall": hall}, 1000.0)
        _failed(_run(campaign, tmp_path, "r2000-10hz"), "c.csv", "out_of_range", "Hall",
                "sample 1000")


def test_glitch_without_declared_rails_fails_the_record(campaign, tmp_path):
    # no adc_range for the Hall channel: a sample of 1e100 (an overflow before) is a glitch
    _edit(campaign / "campaign.yaml", "  Hall: [-10, 10]\n", "")
    path = campaign / "records" / "c.csv"
    ch, _ = _channels(path)
    hall = ch["Hall"].copy()
    hall[777] = 1e100
    _rewrite(path, Hall=hall)
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "c.csv", "glitch", "Hall", "sample 777")
    # the clean record still passes: the test does not judge ordinary samples
    _rewrite(path, Hall=ch["Hall"])
    assert _run(campaign, tmp_path, "r2000-10hz")["status"] == "ok"


def test_a_ringdown_that_does_not_decay_fails(campaign, tmp_path):
    # a constant oscillation gave zeta = 4e-11 and a growing one zeta = -0.011, both ok
    path = campaign / "records" / "rd1.csv"
    ch, fs = _channels(path)
    t = np.arange(ch["Hall"].size) / fs
    drive = np.where(t < 0.2, 1.34 * np.sin(2 * np.pi * 70 * t), 0.0)
    for envelope, word in ((np.ones_like(t), "constant"), (0.01 * np.exp(5 * t), "grows")):
        hall = 2.5 + 0.5 * envelope * np.sin(2 * np.pi * 70 * t)
        _rewrite(path, Hall=hall, Drive=drive)
        s = _run(campaign, tmp_path, "rd1")
        _failed(s, "rd1.csv", "no free decay")
        assert word in s["error"]


def test_runsheet_rpm_0_on_a_turning_rotor_fails(campaign, tmp_path):
    # the record's 1/rev pulse shows 2000 rpm; modelled at rest it was a "valid" 0 rpm point
    _edit(campaign / "runsheet.csv", "r2000-10hz,records/c.csv,response,v,2000,",
          "r2000-10hz,records/c.csv,response,v,0,")
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "rpm_mismatch", "rpm 0", "2000")


def test_runsheet_voltage_0_with_a_driven_record_fails(campaign, tmp_path):
    # the drive carries √2·95 V; at 0 V the point was predicted, and fitted, at rest
    _edit(campaign / "runsheet.csv", "r900-4rev,records/a.tdms,response,f,900,60,95,",
          "r900-4rev,records/a.tdms,response,f,900,60,0,")
    _failed(_run(campaign, tmp_path, "r900-4rev"), "voltage_mismatch", "0 V", "134")


def test_symbolic_link_loop_is_a_failed_record_not_a_traceback(campaign, tmp_path):
    records = campaign / "records"
    (records / "c.csv").unlink()
    (records / "c.csv").symlink_to("c.csv")
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "loop of symbolic links")
    problems = runsheet_problems(campaign)[1]
    assert any("loop of symbolic links" in p.message for p in problems)


def test_control_files_linked_outside_the_campaign_are_refused(campaign, tmp_path):
    sheet = campaign / "runsheet.csv"
    outside = tmp_path / "elsewhere.csv"
    outside.write_text(sheet.read_text())
    sheet.unlink()
    sheet.symlink_to(outside)
    problems = runsheet_problems(campaign)[1]
    assert problems and "outside the campaign folder" in problems[0].message


def test_windows_1252_run_sheet_is_read(campaign):
    # Excel's plain "CSV" on a western Windows system: a note with é was 'utf-8' codec can't
    # decode byte 0xe9 in position 169
    sheet = campaign / "runsheet.csv"
    rows = list(csv.reader(sheet.read_text().splitlines()))
    notes = rows[0].index("notes")
    rows[1][notes] = "répété, côté moyeu"
    sheet.write_bytes("\r\n".join(",".join(f'"{c}"' if "," in c else c for c in r)
                                  for r in rows).encode("cp1252") + b"\r\n")
    assert read_runsheet(campaign)[0]["notes"] == "répété, côté moyeu"


def test_yaml_exponent_without_a_point_is_a_number(campaign, tmp_path):
    # PyYAML (YAML 1.1) reads 1e2 as the string '1e2': "'1e2' is not of type 'number'"
    _edit(campaign / "campaign.yaml", "gain: 100.0", "gain: 1e2")
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "ok", s
    assert abs(s["results"]["drive_amplitude_V"] - np.sqrt(2) * 95) < 0.01 * 134.35


def test_ringdown_with_a_long_quiet_tail_is_not_a_glitch_but_1e100_is(campaign, tmp_path):
    # a ring-down whose signal is 0.3 % of a long record: the percentile glitch test would take
    # the decay for a glitch, so ring-downs get only the absolute bound
    _edit(campaign / "campaign.yaml", "  Hall: [-10, 10]\n", "")
    path = campaign / "records" / "rd1.csv"
    ch, fs = _channels(path)
    quiet = 60 * ch["Hall"].size
    hall = np.concatenate([ch["Hall"], np.full(quiet, np.median(ch["Hall"][-100:]))
                           + 1e-4 * np.random.default_rng(2).standard_normal(quiet)])
    drive = np.concatenate([ch["Drive"], np.zeros(quiet)])
    _rewrite(path, Hall=hall, Drive=drive)
    s = _run(campaign, tmp_path, "rd1")
    assert s["status"] == "ok", s["error"]
    hall[1234] = 1e100
    _rewrite(path, Hall=hall, Drive=drive)
    _failed(_run(campaign, tmp_path, "rd1"), "rd1.csv", "glitch", "sample 1234")


def test_flap_channel_must_come_out_as_an_angle(campaign, tmp_path):
    # fuzzing round 2: without a calibration the Hall volts were read as radians (32 deg for
    # 4.5), and pint converts any dimensionless unit (percent, count, none) to radians
    yaml_path = campaign / "campaign.yaml"
    text = yaml_path.read_text()
    assert "    unit: deg\n" in text
    for unit in ("percent", "count", "''"):
        yaml_path.write_text(text.replace("    unit: deg\n", f"    unit: {unit}\n", 1))
        _failed(_run(campaign, tmp_path, "r2000-10hz"), "flap", "angle")
    yaml_path.write_text(text)
    assert _run(campaign, tmp_path, "r2000-10hz")["status"] == "ok"


def test_calibration_off_by_a_factor_gives_no_flap_angle_of_millions(campaign, tmp_path):
    # a polynomial slope of 7.6e6 for 7.6 gave a flap amplitude of 4.3e6 deg as ok
    yaml_path = campaign / "campaign.yaml"
    text = yaml_path.read_text()
    start = text.index("polynomial: [") + len("polynomial: [")
    coeffs = text[start:text.index("]", start)].split(",")
    coeffs[1] = f" {float(coeffs[1]) * 1e6:g}"
    yaml_path.write_text(text[:start] + ",".join(coeffs) + text[text.index("]", start):])
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "implausible_flap_angle", "Hall")


def test_balance_loads_no_rotor_stand_carries_are_refused(campaign, tmp_path):
    # fuzzing round 3: a header unit 'MV' (megavolt, read literally) for 'mV' gave a thrust of
    # 2e9 N as ok; the reference is the bound itself (1e6 N, over ten times a full-scale
    # heavy-lift rotor's thrust), crossed here by a factor 1e9
    assert _run(campaign, tmp_path, "r2000-10hz")["status"] == "ok"
    _edit(campaign / "records" / "c.csv", "Bal1 [mV],Bal2 [mV],Bal3 [mV]",
          "Bal1 [MV],Bal2 [MV],Bal3 [MV]")
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "implausible_load", "thrust", "c.csv")


def test_adc_range_key_naming_no_channel_is_said(campaign):
    from smartrotor.records.campaign import load_campaign

    _edit(campaign / "campaign.yaml", "  Hall: [-10, 10]\n", "  Hal: [-10, 10]\n")
    warnings = load_campaign(campaign).warnings
    assert any(w.key == "adc_range/Hal" and "names no channel" in w.message for w in warnings)


def test_decimal_comma_file_with_a_dot_in_a_number_is_refused(tmp_path):
    # fuzzing round 2: '1.380' (1380 with a thousands separator) beside '-883' was read as 1.38
    from smartrotor.errors import RecordError

    path = tmp_path / "german.csv"
    rows = ["Time [s];Hall [V];Bal1 [uV]"] + [f"{i / 1000:.3f};2,5;-883".replace(".", ",")
                                              for i in range(50)]
    rows[10] = "0,009;2,5;1.380"
    path.write_text("\n".join(rows) + "\n")
    try:
        read_record(path)
    except RecordError as exc:
        text = str(exc)
    else:
        raise AssertionError("read a '.' in a decimal-comma file")
    assert "german.csv line 11" in text and "Bal1" in text and "'1.380'" in text
    # fuzzing round 4: a '.' number in one column is evidence for every column: '1,380' rpm
    # beside '12.5' was read as 1.38 while only the thrust column was refused
    path.write_text("time [ms];rpm;thrust\n0;1,380;12.5\n1;1,381;12.6\n2;1,379;12.4\n")
    with pytest.raises(RecordError, match="line 2: column 'thrust'"):
        read_record(path)
    # a '.' in a text cell is no number: the file reads, the text column is listed
    path.write_text("time [ms];Hall [V];note\n0;2,5;fw v1.2\n1;2,6;fw v1.2\n2;2,4;x\n")
    rec = read_record(path)
    assert rec.info["note"].kind == "text" and rec.channels["Hall"][1] == 2.6
    path.write_text("\n".join(r for i, r in enumerate(rows) if i != 10) + "\n")
    assert read_record(path).channels                      # without it the file reads


def test_record_named_in_another_case_or_a_folder_is_said(campaign, tmp_path):
    _edit(campaign / "runsheet.csv", "r2000-10hz,records/c.csv,", "r2000-10hz,records/C.csv,")
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "'c.csv' differs only in case")
    (campaign / "records" / "d.csv").mkdir()
    _edit(campaign / "runsheet.csv", "r2000-10hz,records/C.csv,", "r2000-10hz,records/d.csv,")
    _failed(_run(campaign, tmp_path, "r2000-10hz"), "is a folder")


def test_drive_far_from_the_run_sheet_voltage_fails(campaign, tmp_path):
    # 1e-9 V on the run sheet against a 134 V drive was a warning, and predicted at 1e-9 V
    _edit(campaign / "runsheet.csv", "r900-4rev,records/a.tdms,response,f,900,60,95,",
          "r900-4rev,records/a.tdms,response,f,900,60,1e-9,")
    _failed(_run(campaign, tmp_path, "r900-4rev"), "voltage_mismatch")


def test_tdms_start_properties_that_are_no_number_or_time_are_conflicts(tmp_path):
    # fuzzing round 2: wf_start_offset "abc" (or NaN) was read as 0 and a wf_start_time of
    # "garbage" turned the absolute-start comparison off, both silently
    from nptdms import ChannelObject, TdmsWriter

    data = np.sin(np.linspace(0, 20, 2000))
    for props, word in (({"wf_start_offset": "abc"}, "wf_start_offset"),
                        ({"wf_start_time": "garbage"}, "wf_start_time"),
                        ({}, None)):
        path = tmp_path / f"rec{len(props)}{word}.tdms"
        with TdmsWriter(str(path)) as writer:
            writer.write_segment([ChannelObject("g", "Hall", data,
                                                properties={"wf_increment": 0.001, **props})])
        info = next(iter(read_record(path).info.values()))
        if word is None:
            assert info.rate_conflict == "" and info.rate_hz == 1000.0
        else:
            assert word in info.rate_conflict and "Hall" in info.rate_conflict


def test_lvm_with_decimal_commas_and_no_decimal_separator_line_is_said(tmp_path):
    # fuzzing round 2: lvm-read evaluated '0,001' and the message was a Python SyntaxError
    import re

    from smartrotor.errors import RecordError
    from smartrotor.records.writers import write_lvm

    path = tmp_path / "comma.lvm"
    write_lvm(path, {"Hall": np.sin(np.linspace(0, 20, 500))}, 1000.0, {"Hall": "V"})
    text = path.read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith("Decimal_Separator")]
    text = "\n".join(re.sub(r"(\d)\.(\d)", r"\1,\2", ln) for ln in lines) + "\n"
    path.write_text(text)
    try:
        read_record(path)
    except RecordError as exc:
        message = str(exc)
    else:
        message = ""
    assert "comma.lvm" in message and "Decimal_Separator" in message, message
    assert "SyntaxError" not in message
