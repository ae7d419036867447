"""Every quality problem, each with a deliberately broken file, through the per-record pipeline.

A fatal problem gives status 'failed' with a message naming file, channel and problem; a
non-fatal one is flagged and the record processed.  Nothing raises.
"""

import numpy as np
import pytest

from smartrotor.pipeline.ingest import process_run
from smartrotor.records.registry import read_record
from smartrotor.rig.sensors import write_record


def _channels(path):
    rec = read_record(path)
    return {k.rsplit("/", 1)[-1]: v.copy() for k, v in rec.channels.items()}, rec.sample_rate_hz


def _run(campaign, tmp_path, run_id):
    return process_run(campaign, run_id, tmp_path / f"{run_id}.h5", tmp_path / f"{run_id}.json")


def _edit_runsheet(campaign, old, new):
    p = campaign / "runsheet.csv"
    p.write_text(p.read_text().replace(old, new, 1))


def _codes(summary):
    return [f["code"] for f in summary["quality_flags"]]


def test_clean_records_have_no_flags(campaign, tmp_path):
    for run_id in ("r900-4rev", "r900-1rev", "r2000-10hz", "rd1", "rd2"):
        s = _run(campaign, tmp_path, run_id)
        assert s["status"] == "ok", s["error"]
        assert _codes(s) == []


def _break(campaign, name, fn):
    path = campaign / "records" / name
    ch, fs = _channels(path)
    ch, fs = fn(ch, fs)
    path.unlink()
    write_record(path, ch, fs)


@pytest.mark.parametrize("file,run_id,fn,code,channel", [
    ("a.tdms", "r900-4rev", lambda c, fs: ({k: v for k, v in c.items() if k != "Hall"}, fs),
     "missing_channel", "Hall"),
    ("c.csv", "r2000-10hz", lambda c, fs: ({**c, "Hall": np.where(np.arange(c["Hall"].size) == 50,
                                                               np.nan, c["Hall"])}, fs),
     "nonfinite", "Hall"),
    ("a.tdms", "r900-4rev", lambda c, fs: ({k: v[: int(0.25 * fs)] for k, v in c.items()}, fs),
     "too_few_revolutions", "OncePerRev"),
    ("b.lvm", "r900-1rev", lambda c, fs: ({**c, "OncePerRev": 0.01 * np.sin(c["Hall"])}, fs),
     "pulse_missing", "OncePerRev"),
])
def test_fatal_problems(campaign, tmp_path, file, run_id, fn, code, channel):
    _break(campaign, file, fn)
    s = _run(campaign, tmp_path, run_id)
    assert s["status"] == "failed"
    assert code in s["error"] and channel in s["error"] and file in s["error"]
    assert code in _codes(s)
    assert (tmp_path / f"{run_id}.h5").is_file()


def test_irregular_pulse_missing_pulses(campaign, tmp_path):
    def drop(c, fs):
        p = c["OncePerRev"].copy()
        n = p.size
        p[int(0.3 * n):int(0.3 * n) + int(0.15 * fs)] = 0.0  # two pulses lost
        return {**c, "OncePerRev": p}, fs

    _break(campaign, "a.tdms", drop)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "failed" and "pulse_irregular" in s["error"]


def test_extra_channel_listed_not_judged(campaign, tmp_path):
    _break(campaign, "b.lvm", lambda c, fs: ({**c, "Spare": np.full_like(c["Hall"], np.nan)}, fs))
    s = _run(campaign, tmp_path, "r900-1rev")
    assert s["status"] == "ok" and _codes(s) == []  # an all-NaN unmapped column is not judged
    assert s["unmapped_channels"] == ["Spare"]


def test_clipping_at_adc_rail(campaign, tmp_path):
    def clip(c, fs):
        h = c["Hall"].copy()
        h[::50] = 10.0  # 2 % of samples at the +10 V rail of campaign.yaml adc_range
        return {**c, "Hall": h}, fs

    _break(campaign, "a.tdms", clip)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert "clipping" in _codes(s) and s["status"] == "ok"


def test_flat_top_without_rails(campaign, tmp_path):
    def clip(c, fs):
        b = c["Bal1"]
        return {**c, "Bal1": np.minimum(b, np.percentile(b, 90))}, fs

    _break(campaign, "a.tdms", clip)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert "clipping" in _codes(s)


def test_flat_lined_channels(campaign, tmp_path):
    """A dead flap sensor (every sample 0.731 V) gave status ok, usable for the
    identification, with a flap amplitude of 1e-15 deg and an arbitrary phase."""
    _break(campaign, "a.tdms", lambda c, fs: ({**c, "Hall": np.full_like(c["Hall"], 0.731)}, fs))
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "failed" and "flat_channel" in _codes(s)
    assert "a.tdms" in s["error"] and "Rotor/Hall" in s["error"] and "0.731" in s["error"]
    assert not s["usable_for_identification"]


def test_flat_optional_channel_warns(campaign, tmp_path):
    _break(campaign, "a.tdms", lambda c, fs: ({**c, "Bal3": np.zeros_like(c["Bal3"])}, fs))
    s = _run(campaign, tmp_path, "r900-4rev")
    flat = [f for f in s["quality_flags"] if f["code"] == "flat_channel"]
    assert s["status"] == "ok" and len(flat) == 1 and not flat[0]["fatal"]
    assert "Rotor/Bal3" in flat[0]["message"]


def test_sample_rate_mismatch_between_tdms_channels(campaign, tmp_path):
    from nptdms import ChannelObject, TdmsWriter

    path = campaign / "records" / "a.tdms"
    ch, fs = _channels(path)
    objs = [ChannelObject("Rotor", k, v, properties={
        "wf_increment": 1.0 / (fs * (1.1 if k == "Drive" else 1.0)), "unit_string": "V"})
        for k, v in ch.items()]
    with TdmsWriter(str(path)) as w:
        w.write_segment(objs)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "failed" and "different rates" in s["error"]
    assert "Drive" in s["error"] and "a.tdms" in s["error"] and "mixed_rates" in _codes(s)


def test_sample_rate_irregular_csv_time(campaign, tmp_path):
    path = campaign / "records" / "c.csv"
    lines = path.read_text().splitlines()
    cells = lines[500].split(",")
    cells[0] = repr(float(cells[0]) + 0.0004)  # one step 40 % long
    lines[500] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    s = _run(campaign, tmp_path, "r2000-10hz")
    assert s["status"] == "failed" and "time_irregular" in s["error"] and "c.csv" in s["error"]


def test_sample_rate_unlike_campaign(campaign, tmp_path):
    _break(campaign, "c.csv", lambda c, fs: (c, fs * 1.25))
    s = _run(campaign, tmp_path, "r2000-10hz")
    assert s["status"] == "failed" and "sample_rate_mismatch" in _codes(s)
    assert "1250 Hz" in s["error"] and "c.csv" in s["error"]


def test_drive_frequency_and_rpm_mismatch(campaign, tmp_path):
    _edit_runsheet(campaign, "r900-4rev,records/a.tdms,response,f,900,60,",
                   "r900-4rev,records/a.tdms,response,f,930,61,")
    s = _run(campaign, tmp_path, "r900-4rev")  # 3.2 % and 1.6 % off: warnings
    assert s["status"] == "ok"
    assert set(_codes(s)) == {"drive_frequency_mismatch", "rpm_mismatch"}
    assert not any(f["fatal"] for f in s["quality_flags"])
    assert s["results"]["analysis_frequency_hz"] == pytest.approx(60.0, rel=1e-4)


def test_broken_campaign_yaml_and_missing_file(campaign, tmp_path):
    _edit_runsheet(campaign, "records/c.csv", "records/none.csv")
    s = _run(campaign, tmp_path, "r2000-10hz")
    assert s["status"] == "failed" and "none.csv" in s["error"]
    (campaign / "campaign.yaml").write_text("facility: [\n")
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "failed" and "campaign.yaml" in s["error"]


def test_channel_name_in_two_groups_is_named_ambiguous(campaign, tmp_path):
    """npTDMS reads 'Rotor/Hall' and 'Rotor - Decimated/Hall' as two channels: the campaign's
    bare 'Hall' is ambiguous, and the failure must say so rather than 'not in the record'."""
    from nptdms import ChannelObject, TdmsFile, TdmsWriter

    path = campaign / "records" / "a.tdms"
    objects = [ChannelObject(g.name, c.name, c[:], properties=dict(c.properties))
               for g in TdmsFile.read(path).groups() for c in g.channels()]
    hall = next(o for o in objects if o.channel == "Hall")
    objects.append(ChannelObject("Rotor - Decimated", "Hall", hall.data[::10],
                                 properties={"wf_increment": 10 * hall.properties["wf_increment"]}))
    with TdmsWriter(str(path)) as writer:
        writer.write_segment(objects)
    s = _run(campaign, tmp_path, "r900-4rev")
    assert s["status"] == "failed" and "missing_channel" in _codes(s)
    assert "ambiguous" in s["error"] and "Rotor - Decimated/Hall" in s["error"]


def test_check_range_rails_glitches_and_pulses():
    # reference: the declared rails and the signal's own percentiles (smartrotor.records.quality)
    from smartrotor.records.quality import check_range

    t = np.arange(20000) / 2000.0
    hall = 2.5 + 0.5 * np.sin(2 * np.pi * 15 * t)
    assert check_range(hall, "Hall", (-10, 10)) == []
    at_rail = hall.copy()
    at_rail[5] = 10.05                              # within 1 % of the range: a reading
    assert check_range(at_rail, "Hall", (-10, 10)) == []
    beyond = hall.copy()
    beyond[7] = 10.5
    (flag,) = check_range(beyond, "Hall", (-10, 10))
    assert flag.code == "out_of_range" and flag.fatal and "sample 7" in flag.message
    spike = hall.copy()
    spike[9] = 2.5 + 60 * 0.5                       # 60 half-ranges from the median
    (flag,) = check_range(spike, "Hall")
    assert flag.code == "glitch" and flag.fatal and "sample 9" in flag.message
    spike[9] = 2.5 + 40 * 0.5                       # 40: a large, but possible, excursion
    assert check_range(spike, "Hall") == []
    # a 1/rev train whose pulses are 0.1 % of the samples is not a glitch when exempted
    pulse = np.zeros_like(t)
    pulse[::1000] = 5.0
    assert check_range(pulse, "OncePerRev", (-10, 10), glitches=False) == []


def test_check_voltage_zero_on_the_run_sheet():
    from smartrotor.records.quality import check_voltage

    (flag,) = check_voltage(134.35, 0.0, 1.0, "Drive", "drive")
    assert flag.code == "voltage_mismatch" and flag.fatal
    assert check_voltage(0.01, 0.0, 1.0, "Drive", "drive") == []     # a quiet drive: 0 V is right
    assert check_voltage(134.35, None, 1.0, "Drive", "drive") == []   # nothing to check against


def test_the_table_of_codes_is_the_same_in_the_module_the_readme_and_the_code():
    """The documented codes (quality.py docstring, data/raw/README.md) are the codes raised.

    Reference: the source itself -- every code literal given to ``Flag`` or ``RecordError``
    in ``smartrotor/`` and every reader note code (``NOTE_WARNINGS``) is documented in both
    tables, and every documented code is raised somewhere.
    """
    import re
    from pathlib import Path

    from smartrotor.records import quality

    root = Path(__file__).resolve().parents[2]
    module = set(re.findall(r"^([a-z_]+)\s+(?:yes|no)", quality.__doc__, re.M))
    text = (root / "data/raw/README.md").read_text()
    table = text.split("| code | fatal | rule |\n")[1].split("\n\n")[0]
    readme = set(re.findall(r"^\| `([a-z_]+)` \|", table, re.M))
    source = "\n".join(p.read_text() for p in (root / "smartrotor").rglob("*.py"))
    raised = set(re.findall(r'Flag\("([a-z_]+)"|code="([a-z_]+)"', source))
    raised = {a or b for a, b in raised} | set(quality.NOTE_WARNINGS)
    assert module == readme
    assert raised == module
