"""LVM files as LabVIEW writes them, read against lvm-read (the reference) and the LVM spec.

The files are made here the way the Write To Measurement File Express VI writes them (NI's
"Specification for the LabVIEW Measurement File (.lvm)"): a file header ending in
``***End_of_Header***`` and a blank line, then per segment a channel header whose lines are
padded with separators to the width of the data (two fields per channel with ``X_Columns
Multi``), the column-name row (``X_Value`` ... ``Comment``) and the rows.  Every channel must
come with the values lvm-read gives and the rate ``1 / Delta_X``, or be refused naming the file,
the channel (and row) and what is wrong.
"""

import numpy as np
import pytest

from smartrotor.errors import RecordError
from smartrotor.records.registry import read_record


def labview_lvm(channels, delta_x, *, x_columns="One", sep="\t", decimal=".", units=None,
                segments=1, comment="", newline="\r\n", decimal_key=True):
    """LVM text as LabVIEW writes it: ``channels`` name -> values (NaN: a blank cell)."""
    names = list(channels)
    n_rows = max(len(v) for v in channels.values())
    width = 2 * len(names) if x_columns == "Multi" else len(names)

    def num(v, spec="{:.6f}"):
        return spec.format(v).replace(".", decimal)

    def line(tag, values):
        cells = []
        for v in values:
            cells += [v, ""] if x_columns == "Multi" else [v]
        return sep.join([tag] + cells + [""] * (width - len(cells) + 1))

    out = ["LabVIEW Measurement" + sep, "Writer_Version" + sep + "2",
           "Reader_Version" + sep + "2",
           "Separator" + sep + ("Tab" if sep == "\t" else "Comma")]
    if decimal_key:
        out.append("Decimal_Separator" + sep + decimal)
    out += ["Multi_Headings" + sep + ("Yes" if x_columns == "Multi" else "No"),
            "X_Columns" + sep + x_columns, "Time_Pref" + sep + "Relative",
            "Operator" + sep + "rig", "Date" + sep + "2024/03/01",
            "Time" + sep + "10:00:00" + decimal + "25", "***End_of_Header***" + sep, ""]
    per = n_rows // segments
    for s in range(segments):
        rows = range(s * per, (s + 1) * per if s < segments - 1 else n_rows)
        out += [line("Channels", [str(len(names))] + [""] * (len(names) - 1)),
                line("Samples", [str(int(np.sum(~np.isnan(np.asarray(channels[n])[rows.start:
                                                                             rows.stop]))))
                                 for n in names]),
                line("Date", ["2024/03/01"] * len(names)),
                line("Time", ["10:00:00"] * len(names))]
        if units:
            out.append(line("Y_Unit_Label", units))
        out += [line("X_Dimension", ["Time"] * len(names)),
                line("X0", [num(rows.start * delta_x[n], "{:.16E}") for n in names]),
                line("Delta_X", [num(delta_x[n], "{:.6E}") for n in names]),
                "***End_of_Header***" + sep * (width + 1)]
        heads = ([c for n in names for c in ("X_Value", n)] if x_columns == "Multi"
                 else ["X_Value"] + names)
        out.append(sep.join(heads + ["Comment"]))
        for r in rows:
            cells = [] if x_columns == "Multi" else [
                "" if x_columns == "No" else num(r * delta_x[names[0]])]
            for n in names:
                v = channels[n][r] if r < len(channels[n]) else np.nan
                cell = "" if np.isnan(v) else num(v)
                cells += [num(r * delta_x[n]), cell] if x_columns == "Multi" else [cell]
            if comment and r % 4 == 0:
                cells.append(comment)
            out.append(sep.join(cells))
        out.append("")
    return newline.join(out) + newline


def _lvm_read_reference(raw):
    """Channel name -> (values, Delta_X) as lvm-read gives them (segments joined)."""
    import lvm_read

    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("cp1252")
    lvm = lvm_read.read_str(text)
    multi = lvm.get("X_Columns") == "Multi"
    out = {}
    for s in range(lvm["Segments"]):
        seg, k = lvm[s], -1
        for j, name in enumerate(seg["Channel names"]):
            if name == "Comment" or (name == "X_Value" and lvm.get("X_Columns") != "No"):
                continue
            k += 1
            col = seg["data"][:, j]
            if lvm["Segments"] > 1:
                filled = np.flatnonzero(~np.isnan(col))
                col = col[: filled[-1] + 1 if filled.size else 0]
            vals, dx = out.get(name, (np.empty(0), seg["Delta_X"][2 * k if multi else k]))
            out[name] = (np.concatenate([vals, col]), dx)
    return out


T = np.arange(48) / 2000.0
CHANNELS = {"Hall": np.round(np.sin(2 * np.pi * 50 * T), 6),
            "Drive": np.round(120 * np.cos(2 * np.pi * 50 * T), 6)}
DX = {"Hall": 5e-4, "Drive": 5e-4}
VARIANTS = {
    "tab-one-crlf": {},
    "tab-multi-comma": {"x_columns": "Multi", "decimal": ","},
    "tab-no-comma-comments": {"x_columns": "No", "decimal": ",", "comment": "Stufe 1"},
    "comma-sep-one": {"sep": ",", "newline": "\n"},
    "multi-3-segments": {"x_columns": "Multi", "segments": 3},
    "no-2-segments-comma": {"x_columns": "No", "decimal": ",", "segments": 2},
    "one-units-comments": {"units": ["Volts", "Volts"], "comment": "run 7"},
}


@pytest.mark.parametrize("bom", [False, True], ids=["plain", "bom"])
@pytest.mark.parametrize("variant", VARIANTS, ids=list(VARIANTS))
def test_labview_variants_as_lvm_read(tmp_path, variant, bom):
    text = labview_lvm(CHANNELS, DX, **VARIANTS[variant])
    raw = (b"\xef\xbb\xbf" if bom else b"") + text.encode("utf-8")
    path = tmp_path / "rig.lvm"
    path.write_bytes(raw)
    rec = read_record(path)
    ref = _lvm_read_reference(raw)
    assert sorted(rec.channels) == sorted(ref) == sorted(CHANNELS)
    for name, (values, dx) in ref.items():
        np.testing.assert_array_equal(rec.channels[name], values)
        np.testing.assert_array_equal(rec.channels[name], CHANNELS[name])
        assert rec.channel_rates_hz[name] == pytest.approx(1.0 / dx, rel=1e-12)
        assert rec.info[name].rate_conflict == ""
    assert not any(n.startswith("truncated") for n in rec.notes)


def test_fewer_rows_than_samples_declared_is_noted(tmp_path):
    """The LVM spec's Samples field is the number of samples of the channel in the segment;
    a file holding fewer rows was cut (read as lvm-read reads it, and said)."""
    text = labview_lvm(CHANNELS, DX)
    path = tmp_path / "short.lvm"
    path.write_text(text.replace("Samples\t48\t48", "Samples\t4800\t4800"))
    assert path.read_text() != text
    rec = read_record(path)
    np.testing.assert_array_equal(rec.channel("Hall"),
                                  _lvm_read_reference(path.read_bytes())["Hall"][0])
    note = next(n for n in rec.notes if n.startswith("truncated_file"))
    assert "short.lvm" in note and "'Hall' 4800 declared, 48 rows" in note


def test_latin1_units_and_names(tmp_path):
    chans = {"Temperatur (°C)": CHANNELS["Hall"], "Kraft": CHANNELS["Drive"]}
    text = labview_lvm(chans, {k: 5e-4 for k in chans}, units=["°C", "N"], decimal=",",
                       comment="Lüfter an")
    path = tmp_path / "latin.lvm"
    path.write_bytes(text.encode("latin-1"))
    rec = read_record(path)
    ref = _lvm_read_reference(path.read_bytes())
    assert rec.unit("Temperatur (°C)") == "°C"
    for name, (values, _) in ref.items():
        np.testing.assert_array_equal(rec.channels[name], values)


def test_inf_sample_is_a_sample_not_a_blank(tmp_path):
    """lvm-read reads 'Inf' as inf: a sample (the nonfinite check's), not a blank cell."""
    hall = CHANNELS["Hall"].copy()
    hall[10] = np.inf
    path = tmp_path / "inf.lvm"
    path.write_text(labview_lvm({"Hall": hall, "Drive": CHANNELS["Drive"]}, DX)
                    .replace("inf", "Inf"))
    rec = read_record(path)
    np.testing.assert_array_equal(rec.channel("Hall"),
                                  _lvm_read_reference(path.read_bytes())["Hall"][0])
    assert rec.info["Hall"].rate_conflict == ""
    assert rec.select(["Hall"]).n_samples == 48


def test_blank_cells_name_the_row(tmp_path):
    hall = CHANNELS["Hall"].copy()
    hall[10] = np.nan
    path = tmp_path / "blank.lvm"
    path.write_text(labview_lvm({"Hall": hall, "Drive": CHANNELS["Drive"]}, DX))
    conflict = read_record(path).info["Hall"].rate_conflict
    assert "'Hall'" in conflict and "data row 11" in conflict


def test_header_without_data_says_so(tmp_path):
    text = labview_lvm(CHANNELS, DX)
    path = tmp_path / "cut.lvm"
    path.write_text(text[: text.index("X_Value")])
    with pytest.raises(RecordError, match="no data") as exc:
        read_record(path)
    assert "cut.lvm" in str(exc.value) and "KeyError" not in str(exc.value)


def test_decimal_comma_without_decimal_separator_line_is_refused(tmp_path):
    """Without the header's Decimal_Separator (LVM spec: LVM 2.0 added it) lvm-read takes '.':
    every cell of '0,5' becomes NaN and Delta_X '5,0E-4' a tuple: empty channels, no rate."""
    path = tmp_path / "old.lvm"
    path.write_text(labview_lvm(CHANNELS, DX, decimal=",", decimal_key=False))
    with pytest.raises(RecordError, match="decimal comma") as exc:
        read_record(path)
    assert "old.lvm" in str(exc.value) and "Decimal_Separator" in str(exc.value)


def test_comma_separator_with_decimal_comma_is_refused(tmp_path):
    """Separator Comma with Decimal_Separator ',': lvm-read splits '0,5' into two cells and
    drops the header line 'Decimal_Separator,,' (Hall came out as 0, 500, 1000 ... at 0.2 Hz)."""
    path = tmp_path / "both.lvm"
    path.write_text(labview_lvm(CHANNELS, DX, sep=",", decimal=","))
    with pytest.raises(RecordError, match="cannot be told from the column separator") as exc:
        read_record(path)
    assert "both.lvm" in str(exc.value)


def test_decimal_separator_line_lvm_read_drops_is_refused(tmp_path):
    """lvm-read keeps a file-header line only if it has two fields: 'Decimal_Separator\\t,\\t'
    is dropped, '.' taken, and every '0,5' cell read as NaN (empty channels, no error)."""
    text = labview_lvm(CHANNELS, DX, decimal=",")
    path = tmp_path / "padded.lvm"
    path.write_text(text.replace("Decimal_Separator\t,", "Decimal_Separator\t,\t"))
    assert path.read_text() != text
    with pytest.raises(RecordError, match="lvm-read did not take it") as exc:
        read_record(path)
    assert "padded.lvm" in str(exc.value)


def _edit_channel_line(text, tag, values, segment=0):
    """``text`` with the channel-header line ``tag`` of ``segment`` replaced by ``values``."""
    lines = text.split("\r\n")
    # the file header has its own Date/Time (one field); a channel header's line is padded
    hits = [i for i, line in enumerate(lines)
            if line.startswith(tag + "\t") and line.count("\t") > 2]
    i = hits[segment]
    width = lines[i].count("\t")
    cells = "\t".join(values)
    lines[i] = f"{tag}\t{cells}" + "\t" * (width - len(values))
    return "\r\n".join(lines)


def test_channels_whose_start_times_differ_are_not_taken_as_simultaneous(tmp_path):
    """LVM spec: with Time_Pref Relative a channel's X0 counts from its own Date and Time
    fields.  A drive from a DAQ task started 50 ms after the Hall sensor's was read as
    simultaneous (a load phase 270 deg off at 15 Hz, found by fuzzing); it is refused as the
    TDMS reader refuses different wf_start_time."""
    text = labview_lvm(CHANNELS, DX)
    path = tmp_path / "tasks.lvm"
    times = ["10:00:00.0000000000000000000", "10:00:00.0500000000000000000"]
    path.write_text(_edit_channel_line(text, "Time", times))
    rec = read_record(path)
    assert rec.info["Drive"].start_time == "2024-03-01T10:00:00.050000000"
    with pytest.raises(RecordError, match="start at different times") as exc:
        rec.select(["Hall", "Drive"])
    assert "tasks.lvm" in str(exc.value) and "0.05 s apart" in str(exc.value)
    # equal stamps with LabVIEW's 19 decimals: one acquisition
    path.write_text(_edit_channel_line(text, "Time", [times[0]] * 2))
    assert read_record(path).select(["Hall", "Drive"]).n_samples > 0


def test_a_unit_that_changes_between_segments_is_refused(tmp_path):
    """A later segment declaring V where the first said mV was read in mV (a thrust 1.8 -> 0.96
    N, found by fuzzing): segments in other units are not joined."""
    text = labview_lvm(CHANNELS, DX, units=["V", "mV"], segments=2)
    path = tmp_path / "units.lvm"
    path.write_text(_edit_channel_line(text, "Y_Unit_Label", ["V", "V"], segment=1))
    with pytest.raises(RecordError, match="Y_Unit_Label changes between segments") as exc:
        read_record(path)
    assert "units.lvm" in str(exc.value) and "'Drive'" in str(exc.value)


def test_an_x_axis_that_is_not_time_is_refused(tmp_path):
    """LVM spec: X_Dimension names the X axis (Time, Frequency, ...); Delta_X of a spectrum is
    no sampling interval (it was read as one)."""
    text = labview_lvm(CHANNELS, DX)
    path = tmp_path / "spectrum.lvm"
    path.write_text(_edit_channel_line(text, "X_Dimension", ["Frequency", "Frequency"]))
    with pytest.raises(RecordError, match="X_Dimension 'Frequency'") as exc:
        read_record(path)
    assert "spectrum.lvm" in str(exc.value)
