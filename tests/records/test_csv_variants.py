"""CSV records as spreadsheet and DAQ software write them, against the values written.

No library is the reference for CSV: the reference is the file's own time column (its rate is
the number of steps over the time it spans) and the numbers as printed.
"""

import numpy as np
import pytest

from smartrotor.errors import RecordError
from smartrotor.records.registry import read_record

RATE = 3000.0
N = 3000
T = np.arange(N) / RATE
HALL = np.round(np.sin(2 * np.pi * 45 * T), 5)


def _write(path, header, rows, newline="\n", encoding="utf-8"):
    path.write_bytes((newline.join([*header, *rows]) + newline).encode(encoding))
    return path


def test_time_printed_to_the_resolution_of_the_logger(tmp_path):
    """A 3 kHz record whose time column is printed in ms with one decimal (0.0, 0.3, 0.7,
    1.0 ...): the median step (0.3 ms) gave 3333 Hz and a 'time_irregular' refusal."""
    rows = [f"{t * 1e3:.1f};{v:.5f}".replace(".", ",") for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "logger.csv", ["Zeit [ms];Hall [V]"], rows, newline="\r\n",
                  encoding="cp1252")
    rec = read_record(path)
    assert rec.sample_rate_hz == pytest.approx(RATE, rel=1e-4)
    assert rec.time_irregularity == 0.0
    np.testing.assert_array_equal(rec.channel("Hall"), HALL)


def test_semicolon_decimal_comma_units_row(tmp_path):
    rows = [f"{t:.6f};{v:.5f};{2 * v:.5f}".replace(".", ",")
            for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "units.csv", ["Time;Hall;Drive", "s;V;V"], rows)
    rec = read_record(path)
    # times printed to 1 µs over 1 s: the rate is known to 1e-6 (the median step, 333 or
    # 334 µs, was 0.1 % off)
    assert rec.sample_rate_hz == pytest.approx(RATE, rel=1e-6)
    assert rec.unit("Hall") == "V" and rec.unit("Drive") == "V"
    np.testing.assert_array_equal(rec.channel("Drive"), np.round(2 * HALL, 5))


def test_time_going_back_names_the_line(tmp_path):
    t = T.copy()
    t[[100, 101]] = t[[101, 100]]
    rows = [f"{a:.6f},{v:.5f}" for a, v in zip(t, HALL, strict=True)]
    path = _write(tmp_path / "back.csv", ["time [s],Hall [V]"], rows)
    with pytest.raises(RecordError, match="not increasing") as exc:
        read_record(path)
    assert "back.csv line 103" in str(exc.value)


def test_utf16_unicode_text_export(tmp_path):
    """A spreadsheet's 'Unicode text' export: UTF-16 with its byte-order mark, Tab, decimal
    comma (it was decoded as Windows-1252: no time column found)."""
    rows = [f"{t:.6f}\t{v:.5f}".replace(".", ",") for t, v in zip(T, HALL, strict=True)]
    path = tmp_path / "unicode.csv"
    path.write_bytes(("time [s]\tHall [V]\r\n" + "\r\n".join(rows) + "\r\n").encode("utf-16"))
    rec = read_record(path)
    np.testing.assert_array_equal(rec.channel("Hall"), HALL)
    assert rec.sample_rate_hz == pytest.approx(RATE, rel=1e-6)
    assert not any(n.startswith("text_encoding") for n in rec.notes)


def test_binary_file_named_csv(tmp_path):
    from nptdms import ChannelObject, TdmsWriter

    path = tmp_path / "run.csv"
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([ChannelObject("g", "a", np.arange(10.0))])
    with pytest.raises(RecordError, match="binary file, not CSV text") as exc:
        read_record(path)
    assert "run.csv" in str(exc.value) and "TDMS" in str(exc.value)


def test_quoted_header_with_the_delimiter_inside(tmp_path):
    """RFC 4180 quoting, as spreadsheets write a name holding the delimiter."""
    rows = [f"{t:.6f},{v:.5f},{-v:.5f}" for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "quoted.csv", ['time [s],"Load, axial [N]","Hall [V]"'], rows)
    rec = read_record(path)
    assert rec.unit("Load, axial") == "N"
    np.testing.assert_array_equal(rec.channel("Load, axial"), HALL)
    np.testing.assert_array_equal(rec.channel("Hall"), -HALL)


def test_quoted_number_with_a_comma_is_refused_not_guessed(tmp_path):
    """'"1,250"' beside the delimiter ',': 1.25 (decimal comma) or 1250 (thousands)?"""
    rows = [f'{t:.6f},"{v + 1:.3f}"'.replace("1.", "1,") for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "ambiguous.csv", ["time [s],Hall [V]"], rows)
    with pytest.raises(RecordError, match="thousands separator") as exc:
        read_record(path)
    assert "ambiguous.csv line" in str(exc.value) and "'Hall'" in str(exc.value)


def test_absolute_time_column_keeps_its_irregular_steps(tmp_path):
    """POSIX times (1.7e9 s) printed to 1 µs: a step 40 % long must stay 'irregular' (the
    print resolution was once taken as 1 s for numbers that large, hiding it)."""
    t = 1.7e9 + T
    t[1000:] += 0.4 / RATE
    rows = [f"{a:.6f},{v:.5f}" for a, v in zip(t, HALL, strict=True)]
    path = _write(tmp_path / "abs.csv", ["time [s],Hall [V]"], rows)
    rec = read_record(path)
    assert rec.time_irregularity == pytest.approx(0.4, abs=0.01)
    ok = _write(tmp_path / "abs_ok.csv", ["time [s],Hall [V]"],
                [f"{a:.6f},{v:.5f}" for a, v in zip(1.7e9 + T, HALL, strict=True)])
    assert read_record(ok).time_irregularity < 0.01


def test_a_text_column_is_listed_and_refused_only_when_used(tmp_path):
    """An Excel '#N/A' (or an event-marker column of text) in a column no campaign maps failed
    the whole record (found by fuzzing); the column is listed, and refused naming its line
    when it is used."""
    rows = [f"{t:.6f},{v:.5f},{'#N/A' if i == 7 else '21.5'}"
            for i, (t, v) in enumerate(zip(T, HALL, strict=True))]
    path = _write(tmp_path / "na.csv", ["time [s],Hall [V],Temp [degC]"], rows)
    rec = read_record(path)
    np.testing.assert_array_equal(rec.select(["Hall"]).channel("Hall"), HALL)
    assert rec.info["Temp"].kind == "text" and "Temp" not in rec.channels
    with pytest.raises(RecordError, match=r"line 9: column 'Temp': non-numeric value '#N/A'"):
        rec.select(["Hall", "Temp"])


def test_empty_columns_at_the_end_are_dropped(tmp_path):
    """Excel writes 'a,b,,' for columns once used: 'column name(s) [''] repeated' was said."""
    rows = [f"{t:.6f},{v:.5f},," for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "excel.csv", ["time [s],Hall [V],,"], rows)
    rec = read_record(path)
    assert list(rec.channels) == ["Hall"]
    np.testing.assert_array_equal(rec.channel("Hall"), HALL)


def test_excel_sep_line_names_the_delimiter(tmp_path):
    """Excel's 'sep=;' first line (its own convention for the delimiter)."""
    rows = [f"{t:.6f};{v:.5f}".replace(".", ",") for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "sep.csv", ["sep=;", "time [s];Hall [V]"], rows)
    np.testing.assert_array_equal(read_record(path).channel("Hall"), HALL)


def test_time_unit_words_in_any_case(tmp_path):
    """'Time [Sec]' was 'unknown unit Sec' while 'Time_Sec' was read; 'mS' stays millisiemens."""
    rows = [f"{t:.6f},{v:.5f}" for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "sec.csv", ["Time [Sec],Hall [V]"], rows)
    assert read_record(path).sample_rate_hz == pytest.approx(RATE, rel=1e-5)   # printed to 1 us
    path = _write(tmp_path / "ms.csv", ["Time [mS],Hall [V]"], rows)
    with pytest.raises(RecordError, match="mS"):
        read_record(path)


def test_spreadsheet_serial_days_without_a_unit_are_refused(tmp_path):
    """Excel serial dates (days since 1900) in a unitless 'Time' column were read as seconds:
    86400 times the rate, refused only by the rpm check as '8.64e6 % off'."""
    rows = [f"{45000.5 + t / 86400:.12f},{v:.5f}" for t, v in zip(T, HALL, strict=True)]
    path = _write(tmp_path / "days.csv", ["Time,Hall [V]"], rows)
    with pytest.raises(RecordError, match="spreadsheet serial dates"):
        read_record(path)


@pytest.mark.parametrize("delimiter, decimal, spaces", [
    (",", ".", ""), (";", ",", ""), ("\t", ".", " "), ("|", ",", ""), (";", ".", "  ")])
def test_the_fast_parse_gives_the_general_paths_numbers(tmp_path, monkeypatch, delimiter,
                                                        decimal, spaces):
    """numpy's C parser (files whose every cell is a number) against the general path cell by
    cell (Python's float): the same doubles, rate and channels.  Reference: the general path."""
    import smartrotor.records.formats.csv as reader

    rng = np.random.default_rng(1)
    values = rng.standard_normal((400, 3)) * [1.0, 1e-4, 3e5]
    rows = [delimiter.join([f"{t:.7f}"] + [f"{spaces}{v:.9g}" for v in row]).replace(
        ".", decimal) for t, row in zip(np.arange(400) / 2000.0, values, strict=True)]
    path = _write(tmp_path / "n.csv", [delimiter.join(["time [s]", "a [V]", "b [V]", "c [N]"])],
                  rows)
    taken, parse = [], reader._fast_samples
    monkeypatch.setattr(reader, "_fast_samples", lambda *args: taken.append(parse(*args))
                        or taken[-1])
    fast = read_record(path)
    assert taken[-1] is not None                      # the fast path was taken
    monkeypatch.setattr(reader, "_fast_samples", lambda *args: None)
    general = read_record(path)
    assert list(fast.channels) == list(general.channels) == ["a", "b", "c"]
    for k in fast.channels:
        np.testing.assert_array_equal(fast.channels[k], general.channels[k])
    assert fast.sample_rate_hz == general.sample_rate_hz
    assert fast.notes == general.notes
