"""TDMS files as other labs' software writes them, read against npTDMS (the reference).

Every channel must come with the values and rate npTDMS gives (``channel[:]``, ``1 /
wf_increment``), or be refused naming the file, the channel and what is unsupported.  The files
are written here with npTDMS's own writer, or are npTDMS's test files and generated test
scenarios (``nptdms/test/data``, ``nptdms.test.scenarios``, shipped with npTDMS).
"""

from pathlib import Path

import numpy as np
import pytest
from nptdms import ChannelObject, GroupObject, RootObject, TdmsFile, TdmsWriter

from smartrotor.errors import RecordError
from smartrotor.records.registry import read_record


def _write(path, *objects, segments=1):
    with TdmsWriter(path) as writer:
        for _ in range(segments):
            writer.write_segment(list(objects))
    return path


def _assert_as_nptdms(path):
    """Every numeric channel as npTDMS reads it (values, 1 / wf_increment); the rest listed."""
    rec = read_record(path)
    for group in TdmsFile.read(path).groups():
        for ch in group.channels():
            key = f"{group.name}/{ch.name}"
            data = ch[:]
            if data.dtype.kind in "OSUcV":
                assert key not in rec.channels and rec.info[key].kind == "text"
                continue
            if np.issubdtype(data.dtype, np.datetime64):
                ns = data.astype("datetime64[ns]").astype(np.int64)
                np.testing.assert_allclose(rec.channels[key], ns / 1e9, rtol=0, atol=1e-6)
                continue
            np.testing.assert_array_equal(rec.channels[key], data.astype(float))
            inc = ch.properties.get("wf_increment")
            if inc is not None and ch.properties.get("wf_xunit_string", "s") == "s":
                assert rec.channel_rates_hz[key] == pytest.approx(1.0 / inc, rel=1e-12)
    return rec


def _nptdms_test_files():
    import nptdms.test

    return sorted((Path(nptdms.test.__file__).parent / "data").glob("*.tdms"))


@pytest.mark.parametrize("path", _nptdms_test_files(), ids=lambda p: p.name)
def test_nptdms_test_files_read_as_nptdms(path):
    """npTDMS's genuine LabVIEW test files (DAQmx raw data, big-endian, digital lines)."""
    _assert_as_nptdms(path)


def _scenarios():
    from nptdms.test import scenarios

    return [pytest.param(p.values[0], id=p.id) for p in scenarios.get_scenarios()]


@pytest.mark.parametrize("generated", _scenarios())
def test_nptdms_scenarios_read_as_nptdms(tmp_path, generated):
    """npTDMS's generated scenarios: interleaved data, chunks, segments without metadata,
    incomplete last segments; complex-only files are refused naming the channels."""
    path = tmp_path / "scenario.tdms"
    path.write_bytes(generated.get_bytes_io_file().getvalue())
    kinds = {ch[:].dtype.kind for g in TdmsFile.read(path).groups() for ch in g.channels()}
    if kinds and kinds <= set("OSUcV"):
        with pytest.raises(RecordError, match="no numeric channel") as exc:
            read_record(path)
        assert "scenario.tdms" in str(exc.value)
        return
    _assert_as_nptdms(path)


def test_multi_group_file_as_lab_software_writes_it(tmp_path):
    """Groups of different lengths and rates, a decimated group, DAQmx-style unit and scaling
    properties, an int16 channel with a linear scale, an empty, a string and a timestamp
    channel, three segments and a .tdms_index file beside it."""
    t = np.arange(200) / 5000.0
    hall = np.round(np.sin(2 * np.pi * 60 * t), 6)
    stamps = np.datetime64("2024-03-01T10:00:00") + np.arange(5) * np.timedelta64(1, "s")
    scale = {"NI_Number_Of_Scales": 1, "NI_Scaling_Status": "unscaled",
             "NI_Scale[0]_Scale_Type": "Linear", "NI_Scale[0]_Linear_Slope": 3.05e-4,
             "NI_Scale[0]_Linear_Y_Intercept": 0.01,
             "NI_Scale[0]_Linear_Input_Source": np.uint32(0xFFFFFFFF)}
    wave = {"wf_increment": 1 / 5000.0, "wf_start_offset": 0.0, "wf_samples": 200,
            "wf_start_time": np.datetime64("2024-03-01T10:00:00"), "wf_xunit_string": "s"}
    path = tmp_path / "rig.tdms"
    with TdmsWriter(str(path), index_file=True) as writer:
        for seg in range(3):
            writer.write_segment([
                RootObject({"name": "rig"}), GroupObject("Rotor", {"rpm": 900.0}),
                ChannelObject("Rotor", "Hall", hall,
                              properties={**wave, "NI_UnitDescription": "Volts"}),
                ChannelObject("Rotor", "Drive", (np.arange(200) % 300 - 150).astype(np.int16),
                              properties={**wave, **scale, "unit_string": "V"}),
                ChannelObject("Rotor", "Spare", np.array([], dtype=np.float64),
                              properties=wave),
                ChannelObject("Rotor - Decimated", "Hall", hall[::50],
                              properties={**wave, "wf_increment": 50 / 5000.0}),
                ChannelObject("Log", "Time", stamps),
                ChannelObject("Log", "Operator", np.array(["ab", "cd", "ef", "gh", "ij"])),
                ChannelObject("Log", "T", np.arange(5.0) + seg,
                              properties={"unit_string": "Deg C"}),
            ])
    assert (tmp_path / "rig.tdms_index").is_file()
    rec = _assert_as_nptdms(path)
    assert rec.rate("Rotor/Hall") == pytest.approx(5000.0)
    assert rec.rate("Rotor - Decimated/Hall") == pytest.approx(100.0)
    assert rec.info["Rotor/Spare"].kind == "empty"
    assert rec.unit("Rotor/Hall") == "Volts" and rec.unit("Log/T") == "Deg C"
    assert rec.rate("Log/T") == pytest.approx(1.0, rel=1e-9)  # from the timestamps


def test_channel_keys_colliding_across_groups_are_refused(tmp_path):
    """npTDMS reads group 'A/B' channel 'c' and group 'A' channel 'B/c' as two channels: both
    would be key 'A/B/c', one silently replaced by the other (wrong samples, wrong rate)."""
    path = _write(tmp_path / "collide.tdms",
                  ChannelObject("A/B", "c", np.arange(10.0), properties={"wf_increment": 1e-3}),
                  ChannelObject("A", "B/c", -np.arange(10.0), properties={"wf_increment": 2e-3}))
    assert len(TdmsFile.read(path).groups()) == 2
    with pytest.raises(RecordError, match="cannot be told apart") as exc:
        read_record(path)
    assert "collide.tdms" in str(exc.value) and "'A/B/c'" in str(exc.value)


def test_scaling_npTDMS_cannot_apply_is_refused(tmp_path):
    """npTDMS returns the raw int16 counts of a channel whose NI_Scale type it does not know
    (it only logs a warning): they must not be read as volts."""
    props = {"wf_increment": 1e-4, "NI_Number_Of_Scales": 1, "NI_Scale[0]_Scale_Type": "Reciprocal",
             "NI_UnitDescription": "Volts"}
    path = _write(tmp_path / "scaled.tdms",
                  ChannelObject("g", "bridge", np.arange(-5, 5, dtype=np.int16),
                                properties=props),
                  ChannelObject("g", "ok", np.arange(10.0), properties={"wf_increment": 1e-4}))
    assert TdmsFile.read(path)["g"]["bridge"][0] == -5  # npTDMS: raw counts
    rec = read_record(path)
    assert "g/bridge" not in rec.channels
    with pytest.raises(RecordError, match="cannot be read: Unsupported scale type: Reciprocal"):
        rec.channel("bridge")
    np.testing.assert_array_equal(rec.channel("ok"), np.arange(10.0))


def test_spectrum_waveform_has_no_sample_rate(tmp_path):
    """A LabVIEW spectrum saved as a waveform: wf_xunit_string 'Hz', wf_increment = df."""
    path = _write(tmp_path / "fft.tdms",
                  ChannelObject("FFT", "Hall", np.arange(10.0),
                                properties={"wf_increment": 0.5, "wf_xunit_string": "Hz"}))
    rec = read_record(path)
    np.testing.assert_array_equal(rec.channel("Hall"), TdmsFile.read(path)["FFT"]["Hall"][:])
    assert np.isnan(rec.rate("Hall"))
    with pytest.raises(RecordError, match="wf_xunit_string is 'Hz'") as exc:
        rec.select(["Hall"])
    assert "fft.tdms" in str(exc.value) and "FFT/Hall" in str(exc.value)


def test_empty_foreign_and_cut_files_say_what_is_wrong(tmp_path):
    good = _write(tmp_path / "good.tdms",
                  ChannelObject("g", "a", np.arange(100.0), properties={"wf_increment": 1e-3}))
    data = good.read_bytes()
    cases = {"empty.tdms": (b"", "empty file"),
             "text.tdms": (b"LabVIEW Measurement\n", "not a TDMS file"),
             "index.tdms": (b"TDSh" + data[4:], "TDMS index file"),
             "lead.tdms": (data[:12], "cut short"),
             "meta.tdms": (data[:40], "cut short")}
    for name, (content, match) in cases.items():
        path = tmp_path / name
        path.write_bytes(content)
        with pytest.raises(RecordError, match=match) as exc:
            read_record(path)
        assert name in str(exc.value)


def test_cut_last_segment_is_read_as_nptdms_and_noted(tmp_path):
    path = _write(tmp_path / "cut.tdms",
                  ChannelObject("g", "a", np.arange(100.0), properties={"wf_increment": 1e-3}),
                  segments=2)
    path.write_bytes(path.read_bytes()[:-20])
    rec = _assert_as_nptdms(path)
    assert len(rec.channel("a")) == 200 - 3
    assert any(n.startswith("truncated_file: cut.tdms was cut") for n in rec.notes)


def test_channels_of_two_acquisitions_are_not_taken_as_one(tmp_path):
    """Two DAQ tasks logged to two groups, the same rate, started 0.25 s apart (their
    wf_start_time, as npTDMS reads it): as one record they were shifted by 0.25 s (phases)."""
    def wave(start):
        return {"wf_increment": 1e-3, "wf_start_offset": 0.0,
                "wf_start_time": np.datetime64(start, "us")}

    path = _write(tmp_path / "tasks.tdms",
                  ChannelObject("Task A", "Hall", np.sin(np.arange(50.0)),
                                properties=wave("2024-03-01T10:00:00.000")),
                  ChannelObject("Task A", "Pulse", np.cos(np.arange(50.0)),
                                properties=wave("2024-03-01T10:00:00.000")),
                  ChannelObject("Task B", "Drive", np.cos(np.arange(50.0)),
                                properties=wave("2024-03-01T10:00:00.250")))
    ref = TdmsFile.read(path)
    assert ref["Task A"]["Hall"].properties["wf_start_time"] != \
        ref["Task B"]["Drive"].properties["wf_start_time"]
    rec = _assert_as_nptdms(path)
    assert rec.select(["Hall", "Pulse"]).n_samples == 50
    with pytest.raises(RecordError, match="start at different times") as exc:
        rec.select(["Hall", "Drive"])
    assert "tasks.tdms" in str(exc.value) and "0.25 s apart" in str(exc.value)
    assert exc.value.code == "unsynchronised_channels"     # not "mixed_rates": one rate
    # no wf_start_time: the wf_start_offset of each channel, as npTDMS's time_track() gives
    path = _write(tmp_path / "offsets.tdms",
                  ChannelObject("g", "Hall", np.zeros(50),
                                properties={"wf_increment": 1e-3, "wf_start_offset": 0.0}),
                  ChannelObject("g", "Drive", np.ones(50),
                                properties={"wf_increment": 1e-3, "wf_start_offset": 0.1}))
    assert TdmsFile.read(path)["g"]["Drive"].time_track()[0] == pytest.approx(0.1)
    with pytest.raises(RecordError, match="start at different times") as exc:
        read_record(path).select(["Hall", "Drive"])
    assert "offsets.tdms" in str(exc.value) and "0.1 s apart" in str(exc.value)


def test_time_channel_without_unit_is_taken_in_seconds_and_says_so(tmp_path):
    path = _write(tmp_path / "clock.tdms",
                  ChannelObject("Log", "Time", np.arange(10.0) * 2.0),  # ms? no unit written
                  ChannelObject("Log", "Hall", np.arange(10.0)))
    rec = read_record(path)
    assert rec.rate("Hall") == pytest.approx(0.5)
    assert rec.info["Log/Hall"].time_unit_assumed
    assert "seconds assumed" in rec.info["Log/Hall"].time_source


def test_a_stale_index_file_beside_the_record_is_not_read(tmp_path):
    """npTDMS takes every segment's metadata from '<file>.tdms_index' when it exists; an index
    left from an earlier file of the name gave a thrust 1000x too large, ok (found by fuzzing).
    The record's own metadata are read: as npTDMS reads the file without the index."""
    path = tmp_path / "run.tdms"
    old = ChannelObject("g", "Bal1", np.arange(50.0), properties={"wf_increment": 1e-3,
                                                                   "unit_string": "mV"})
    with TdmsWriter(str(path), index_file=True) as writer:
        writer.write_segment([old])
    index = tmp_path / "run.tdms_index"
    assert index.is_file()
    new = ChannelObject("g", "Bal1", 1000.0 * np.arange(50.0),
                        properties={"wf_increment": 5e-4, "unit_string": "uV"})
    with TdmsWriter(str(path)) as writer:     # the record rewritten, its old index left
        writer.write_segment([new])
    assert TdmsFile.read(path)["g"]["Bal1"].properties["unit_string"] == "mV"   # npTDMS
    rec = read_record(path)
    assert rec.info["g/Bal1"].unit == "uV" and rec.rate("g/Bal1") == pytest.approx(2000.0)
    np.testing.assert_array_equal(rec.channels["g/Bal1"], 1000.0 * np.arange(50.0))


def _waveform(values, start, increment=1e-3, offset=None):
    props = {"wf_increment": increment, "wf_start_time": start}
    if offset is not None:
        props["wf_start_offset"] = offset
    return ChannelObject("Rotor", "Hall", values, properties=props)


T0 = np.datetime64("2024-03-01T10:00:00.000")


def test_continuous_logging_restates_each_chunks_start_and_is_one_record(tmp_path):
    """LabVIEW's TDMS Write of waveforms in a loop: every segment carries its chunk's own
    wf_start_time (t0 + k n dt); npTDMS keeps the last. One record, starting at the first.
    Reference: the chunk starts written here and the TDMS model (properties of later segments
    overwrite earlier ones, which npTDMS shows)."""
    path = tmp_path / "logged.tdms"
    with TdmsWriter(str(path)) as writer:
        for k in range(3):
            writer.write_segment([_waveform(np.arange(100.0) + 100 * k,
                                            T0 + np.timedelta64(100 * k, "ms"))])
    assert TdmsFile.read(path)["Rotor"]["Hall"].properties["wf_start_time"] == \
        T0 + np.timedelta64(200, "ms")
    rec = read_record(path)
    inf = rec.info["Rotor/Hall"]
    assert inf.rate_conflict == "" and inf.start_time.startswith("2024-03-01T10:00:00.000")
    np.testing.assert_array_equal(rec.channels["Rotor/Hall"], np.arange(300.0))
    # the first segment's properties restated unchanged in every segment: one record too
    path = _write(tmp_path / "restated.tdms", _waveform(np.arange(100.0), T0), segments=3)
    assert read_record(path).info["Rotor/Hall"].rate_conflict == ""


@pytest.mark.parametrize("later", [
    dict(start=T0 + np.timedelta64(600, "s")),                    # ten minutes later
    dict(start=T0 + np.timedelta64(100, "ms") + np.timedelta64(17, "ms")),  # 17 samples late
    dict(start=T0, offset=5.0),                                   # a new wf_start_offset
    dict(start=T0 + np.timedelta64(100, "ms"), increment=5e-4),   # another rate
])
def test_a_second_acquisition_appended_to_the_file_is_refused(tmp_path, later):
    """TDMS Open "open or create" and a second write: npTDMS joins the segments as one record
    (a flap amplitude 3 % off at 0 rpm, ok; found by fuzzing).  Reference: the starts and
    increments written here; the continuation would be T0 + 100 ms at 1 ms."""
    from smartrotor.records.quality import check_timing

    path = tmp_path / "appended.tdms"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([_waveform(np.arange(100.0), T0, offset=0.0)])
        writer.write_segment([_waveform(np.arange(100.0), later["start"],
                                        later.get("increment", 1e-3), later.get("offset"))])
    rec = read_record(path)
    conflict = rec.info["Rotor/Hall"].rate_conflict
    assert "segment 2" in conflict and "two acquisitions" in conflict
    flags = check_timing(rec.info, None)
    assert any(f.code == "time_irregular" and f.fatal and f.channel == "Rotor/Hall"
               for f in flags)


def test_a_scaling_chain_with_a_missing_property_names_it(tmp_path):
    """npTDMS raises KeyError('NI_Scale[0]_Linear_Slope') for an incomplete scale: said so."""
    path = _write(tmp_path / "scale.tdms", ChannelObject(
        "Rotor", "Hall", np.arange(10, dtype=np.int16),
        properties={"wf_increment": 1e-3, "NI_Number_Of_Scales": 1,
                    "NI_Scale[0]_Scale_Type": "Linear", "NI_Scale[0]_Linear_Y_Intercept": 0.0}))
    with pytest.raises(RecordError, match="lacks the property 'NI_Scale.0._Linear_Slope'"):
        read_record(path)


def test_segment_timing_edge_cases_found_by_review(tmp_path):
    """Reference: the TDMS model (a later segment's properties overwrite earlier ones; what
    npTDMS shows as each channel's last properties) and the starts written here.

    - a segment of properties only, then data restarting one channel 0.5 s later: that channel
      starts at +0.5 s (npTDMS too) and the pair is not one acquisition;
    - a channel whose first wf_start_time comes after 100 of its samples starts 100 samples
      before it;
    - continuous logging at 2.5 MHz whose chunk starts are stored to the microsecond is one
      record (a tolerance of half a sample alone refused it);
    - a root property in Windows-1252 does not switch the appended-acquisition check off.
    """
    dt = 1e-3

    def hall(data, **props):
        return ChannelObject("g", "a", data, properties=props)

    path = tmp_path / "props_first.tdms"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([hall([], wf_start_time=T0, wf_increment=dt),
                              ChannelObject("g", "b", [], properties={
                                  "wf_start_time": T0, "wf_increment": dt})])
        writer.write_segment([hall(np.arange(100.0),
                                   wf_start_time=T0 + np.timedelta64(500, "ms")),
                              ChannelObject("g", "b", np.arange(100.0))])
    rec = read_record(path)
    assert rec.info["g/a"].start_time.startswith("2024-03-01T10:00:00.5")
    with pytest.raises(RecordError, match="start at different times"):
        rec.select(["g/a", "g/b"])

    path = tmp_path / "late_stamp.tdms"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([hall(np.arange(100.0), wf_increment=dt)])
        writer.write_segment([hall(np.arange(100.0),
                                   wf_start_time=T0 + np.timedelta64(100, "ms"))])
    assert read_record(path).info["g/a"].start_time.startswith("2024-03-01T10:00:00.000")

    path = tmp_path / "fast.tdms"
    inc, n = 4e-7, 1001
    with TdmsWriter(str(path)) as writer:
        for k in range(3):
            start = T0 + np.timedelta64(round(k * n * inc * 1e6), "us")     # to the us
            writer.write_segment([hall(np.arange(n, dtype=float), wf_increment=inc,
                                       wf_start_time=start)])
    assert read_record(path).info["g/a"].rate_conflict == ""

    from nptdms import RootObject

    path = tmp_path / "latin1.tdms"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([RootObject({"unit": "°C"}), hall(np.arange(100.0),
                                                               wf_increment=dt, wf_start_time=T0)])
        writer.write_segment([hall(np.arange(100.0),
                                   wf_start_time=T0 + np.timedelta64(3600, "s"))])
    raw = path.read_bytes().replace("°C".encode(), b"\xb0C\x00")   # cp1252, same length
    path.write_bytes(raw)
    assert "two acquisitions" in read_record(path).info["g/a"].rate_conflict
