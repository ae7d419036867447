"""Reader of LabVIEW Measurement (LVM) text records (parsed by lvm-read).

What LabVIEW writes, and how it is read:

- **Text**: UTF-8 if the bytes are valid UTF-8, else Windows-1252 (what LabVIEW writes on a
  western Windows system: ``°C``, ``Pressão``).  lvm-read parses the decoded text
  (:func:`lvm_read.read_str`): nothing is ever written beside, or unpickled from, the raw data.
- **Separator** ``Tab`` or ``Comma``, **decimal separator** ``.`` or ``,`` (``Decimal_Separator``).
- **X columns**: ``No`` (none), ``One`` (one X column, the first channel's time), ``Multi``
  (an X column before every channel).  Each channel's header fields (``Samples``, ``Delta_X``,
  ``X0``, ``Y_Unit_Label``) are the fields in its own column.
- **Rate per channel** from its ``Delta_X`` [s]; an X column is checked against ``Delta_X``
  (its steps' irregularity, and a median step that differs by more than 1 % is a conflict).
- **Empty columns** (``Samples 0``) are kept as channels of kind ``empty``; a column with fewer
  ``Samples`` than rows is padded with blanks (NaN) as lvm-read gives it and cut to its length
  when it is used (:meth:`~smartrotor.records.record.Record.select`).
- **Comments**: the ``Comment`` column is not a channel.
- **Segments**: several segments with the same channels and ``Delta_X`` that follow each other
  in time (``X0``) are joined; anything else is refused.
- A file that does not end with an end of line was cut: its last row is dropped (note
  ``truncated_last_line``); channels with fewer rows than their ``Samples`` fields declare are
  read as they are and noted (``truncated_file``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor.errors import RecordError
from smartrotor.records.record import ChannelInfo, Record
from smartrotor.records.registry import register_format
from smartrotor.records.text import decode_text

#: a number written with a decimal comma (``0,001``, ``1,000000E-3``)
_COMMA_NUMBER = re.compile(r"\d,\d")
#: relative difference between an X column's median step and Delta_X that is a conflict
X_STEP_CONFLICT = 0.01


def _field(values: list[Any], index: int) -> Any:
    return values[index] if 0 <= index < len(values) else None


def _number(value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        return math.nan
    return out


def _text(value: Any) -> str:
    return "" if value is None else str(value).strip()


def _segment_channels(seg: dict[str, Any], mode: str, path: Path, index: int) -> list[dict]:
    """Columns of one segment: name, data column, X column, header index."""
    names = [str(n).strip() for n in seg.get("Channel names", [])]
    data = np.asarray(seg.get("data", np.empty((0, 0))), dtype=float)
    if data.ndim != 2:
        data = data.reshape(-1, len(names) or 1)
    first = 1 if mode == "No" else 0
    out, x_col = [], None
    for j, name in enumerate(names):
        if name == "Comment" and j == len(names) - 1:
            continue
        if name == "X_Value" and mode != "No":
            x_col = j
            continue
        out.append({"name": name, "col": j, "x": x_col, "head": j + first - 1})
    declared = int(_number(seg.get("Channels", len(out))) or 0)
    if declared and len(out) != declared:
        raise RecordError(f"{path}: LVM segment {index + 1} declares {declared} channels but its "
                          f"column header names {len(out)} ({', '.join(c['name'] for c in out)}; "
                          "lvm-read reads as many columns as the 'Channels' line has fields)")
    for c in out:
        if c["col"] >= data.shape[1] and data.shape[0]:
            raise RecordError(f"{path}: LVM segment {index + 1}: no data column for channel "
                              f"{c['name']!r}")
    return out


@register_format("lvm", (".lvm",),
                 "LabVIEW Measurement text through lvm-read: UTF-8 or Windows-1252, Tab/Comma, "
                 "decimal `.`/`,`, `X_Columns` No/One/Multi, rate per channel from `Delta_X` "
                 "(X columns checked), empty columns kept, contiguous segments joined")
def read_lvm(path: str | Path) -> Record:
    """Read an LVM file into a :class:`Record` (one channel per column, rates from ``Delta_X``).

    Raises
    ------
    RecordError
        If the file cannot be parsed, or its segments cannot be joined (naming why).
    """
    import lvm_read

    path = Path(path)
    try:
        text, encoding = decode_text(path.read_bytes())
    except OSError as exc:
        raise RecordError(f"{path}: not readable ({exc})") from exc
    if not text.lstrip().startswith("LabVIEW Measurement"):
        raise RecordError(f"{path}: not an LVM file (no 'LabVIEW Measurement' first line)")
    notes: list[str] = []
    if encoding == "cp1252":
        notes.append(f"text_encoding: {path.name} is not UTF-8; decoded as Windows-1252")
    cut = not text.endswith(("\n", "\r"))
    if cut:
        last = text.splitlines()[-1] if text.splitlines() else ""
        notes.append(f"truncated_last_line: {path.name} does not end with an end of line (the "
                     f"file was cut); its last row {last[:40]!r} is dropped")
    try:
        lvm = lvm_read.read_str(text)
    except KeyError as exc:  # a segment header without its column names and data rows
        raise RecordError(f"{path}: LVM file has a channel header but no data (no 'X_Value' "
                          f"column-name row and no rows after it; was the file cut?)") from exc
    except Exception as exc:
        if not _header_value(text, "Decimal_Separator") and not _header_value(
                text, "Separator").startswith("Comma") and any(
                line.startswith(("Delta_X", "X0")) and _COMMA_NUMBER.search(line)
                for line in text.splitlines()):
            # lvm-read evaluates '0,001' as Python and fails before the check below can say it
            raise RecordError(f"{path}: the LVM numbers use decimal commas ('Delta_X' or 'X0') "
                              "but the header has no 'Decimal_Separator' line; add the line "
                              "'Decimal_Separator<TAB>,'") from exc
        raise RecordError(f"{path}: not a readable LVM file ({type(exc).__name__}: "
                          f"{exc})") from exc
    if _header_value(text, "Separator").startswith("Comma") and \
            _header_value(text, "Decimal_Separator").startswith(","):
        raise RecordError(f"{path}: LVM header says 'Separator Comma' and 'Decimal_Separator ,': "
                          "a number's comma cannot be told from the column separator")
    stated = _header_value(text, "Decimal_Separator")[:1]
    if stated and stated != _text(lvm.get("Decimal_Separator")):
        raise RecordError(f"{path}: LVM header line 'Decimal_Separator' says {stated!r} but "
                          "lvm-read did not take it (the line has more than two fields); "
                          "remove the trailing separators of that line")
    if not stated:
        _refuse_unstated_decimal_comma(path, lvm)
    mode = _text(lvm.get("X_Columns", "One")) or "One"
    if mode not in ("No", "One", "Multi"):
        raise RecordError(f"{path}: LVM X_Columns {mode!r} not understood (No, One or Multi)")
    n_seg = int(lvm.get("Segments", 0))
    segments = [lvm[i] for i in range(n_seg) if isinstance(lvm.get(i), dict)
                and "data" in lvm[i]]
    if not segments:
        raise RecordError(f"{path}: LVM file has no data segment")
    if cut:
        last_seg = segments[-1]
        last_seg["data"] = np.asarray(last_seg["data"], dtype=float)[:-1]
    layouts = [_segment_channels(s, mode, path, i) for i, s in enumerate(segments)]
    first = layouts[0]
    names = [c["name"] for c in first]
    if len(set(names)) != len(names):
        dupes = sorted({n for n in names if names.count(n) > 1})
        raise RecordError(f"{path}: LVM channel name(s) {dupes} repeated; rename the columns")
    for i, lay in enumerate(layouts[1:], start=2):
        if [c["name"] for c in lay] != names:
            raise RecordError(f"{path}: LVM segment {i} has other channels than segment 1; only "
                              "segments of the same channels can be joined (split the file)")
    channels: dict[str, np.ndarray] = {}
    info: dict[str, ChannelInfo] = {}
    dx_first = math.nan
    short: list[str] = []  # channels with fewer samples than their Samples fields say
    relative = _text(lvm.get("Time_Pref", "Relative")).lower() != "absolute"
    for k, name in enumerate(names):
        parts, x_parts, n_decl, dx0, x00, unit = [], [], 0, math.nan, math.nan, ""
        n_stated, n_rows = 0.0, 0  # the segments' Samples fields, and their data rows
        start, trimmed = "", 0     # the channel's start (Date, Time); blanks cut off a segment
        for s, (seg, lay) in enumerate(zip(segments, layouts, strict=True)):
            c = lay[k]
            data = np.asarray(seg["data"], dtype=float)
            col = data[:, c["col"]] if data.size else np.empty(0)
            head = c["head"]
            dx = _number(_field(list(seg.get("Delta_X", [])), head))
            x0 = _number(_field(list(seg.get("X0", [])), head))
            u = _text(_field(list(seg.get("Y_Unit_Label", [])), head))
            dim = _text(_field(list(seg.get("X_Dimension", [])), head))
            if dim and dim.lower() != "time":
                raise RecordError(f"{path}: LVM channel {name!r} has X_Dimension {dim!r}: its "
                                  "X axis is not time (a spectrum or another X-Y record), so "
                                  "Delta_X is no sampling interval")
            n_stated += _number(_field(list(seg.get("Samples", [])), head))
            n_rows += int(data.shape[0]) if data.ndim == 2 else 0
            if s == 0:
                dx0, x00, unit = dx, x0, u
                if relative:   # X0 counts from the channel's own Date and Time fields
                    start = _start_stamp(_field(list(seg.get("Date", [])), head),
                                         _field(list(seg.get("Time", [])), head))
            else:
                if not (math.isclose(dx, dx0, rel_tol=1e-9) or (math.isnan(dx)
                                                                and math.isnan(dx0))):
                    raise RecordError(f"{path}: LVM channel {name!r}: Delta_X changes between "
                                      f"segments ({dx0:g} s, then {dx:g} s in segment {s + 1})")
                if u != unit:
                    raise RecordError(f"{path}: LVM channel {name!r}: Y_Unit_Label changes "
                                      f"between segments ({unit!r}, then {u!r} in segment "
                                      f"{s + 1}); segments in other units are not joined "
                                      "(split the file)")
                expect = x00 + n_decl * dx0
                if math.isfinite(x0) and math.isfinite(expect) and abs(x0 - expect) > 0.5 * dx0:
                    blanks = (f"; segment {s} ends with {trimmed} blank or NaN cells of that "
                              "channel, which cannot be told from rows it does not have"
                              if trimmed else "")
                    raise RecordError(
                        f"{path}: LVM segment {s + 1} does not follow segment {s} in time "
                        f"(channel {name!r}: X0 {x0:g} s, expected {expect:g} s){blanks}; "
                        "segments with gaps are not joined (split the file)")
            trimmed = 0
            if len(segments) > 1:  # a segment's rows end at its last sample
                fin = np.flatnonzero(np.isfinite(col))
                end = int(fin[-1] + 1) if fin.size else 0
                trimmed, col = col.size - end, col[:end]
            parts.append(col)
            n_decl += col.size
            if c["x"] is not None and data.size:
                x_parts.append(data[: col.size, c["x"]])
        values = np.concatenate(parts) if parts else np.empty(0)
        rate = 1.0 / dx0 if math.isfinite(dx0) and dx0 > 0 else math.nan
        if k == 0:
            dx_first = dx0
        t0 = x00 if math.isfinite(x00) else 0.0
        # lvm-read gives NaN for a blank (or non-numeric) cell; Inf is a sample (nonfinite)
        filled = np.flatnonzero(~np.isnan(values))
        n_valid = int(filled[-1] + 1) if filled.size else 0
        irregular, conflict = 0.0, ""
        if filled.size and filled.size < n_valid:
            blank = int(np.flatnonzero(np.isnan(values[:n_valid]))[0])
            conflict = (f"channel {name!r} has blank cells between its samples "
                        f"({n_valid - filled.size} of {n_valid}, the first at data row "
                        f"{blank + 1}; or NaN / text there): written interleaved with channels "
                        "of another rate, or not a uniform signal")
        owns_x = mode == "Multi" or math.isclose(dx0, dx_first, rel_tol=1e-9)
        if x_parts and math.isfinite(rate) and owns_x and not conflict:
            x = np.concatenate(x_parts)[:n_valid]
            irregular, conflict = _check_x(x, dx0, name)
        if math.isfinite(n_stated) and n_stated > n_rows + (1 if cut else 0):
            short.append(f"{name!r} {n_stated:g} declared, {n_rows} rows")
        channels[name] = values
        info[name] = ChannelInfo(key=name, name=name, unit=unit, rate_hz=rate, t0_s=t0,
                                 start_time=start, n_samples=n_valid, time_source="Delta_X",
                                 time_irregularity=irregular, rate_conflict=conflict,
                                 kind="signal" if n_valid else "empty")
    if short:
        notes.append(f"truncated_file: {path.name} holds fewer samples than its header's "
                     f"Samples fields declare (was it cut?): {', '.join(short)}")
    return Record.build(path, "lvm", channels, info, notes)


_DATE = re.compile(r"^(\d{4})[/-](\d{1,2})[/-](\d{1,2})$")
_TIME = re.compile(r"^(\d{1,2}):(\d{2}):(\d{2})(?:\.(\d+))?\s*(AM|PM)?$", re.IGNORECASE)


def _start_stamp(date: Any, time: Any) -> str:
    """ISO time of a channel's ``Date`` and ``Time`` header fields ("" if none or unreadable).

    LabVIEW writes ``2024/03/01`` and ``10:15:02.0500000000000000000`` (any number of
    decimals; a 12-hour clock with AM/PM is taken too); with ``Time_Pref Relative`` a channel's
    ``X0`` counts from them, so channels of one file whose stamps differ were not started
    together.  Other forms (a locale's day-first date) give "" and the channels are compared by
    their ``X0`` alone.
    """
    d = _DATE.match(_text(date))
    t = _TIME.match(_text(time))
    if not d or not t:
        return ""
    hour, minute, second = int(t[1]), int(t[2]), int(t[3])
    if t[5]:
        if not 1 <= hour <= 12:
            return ""
        hour = hour % 12 + (12 if t[5].upper() == "PM" else 0)
    frac = (t[4] or "")[:9]
    stamp = (f"{int(d[1]):04d}-{int(d[2]):02d}-{int(d[3]):02d}T{hour:02d}:{minute:02d}:"
             f"{second:02d}" + (f".{frac}" if frac else ""))
    try:
        if np.isnat(np.datetime64(stamp, "ns")):
            return ""
    except (TypeError, ValueError):
        return ""
    return stamp


def _file_header(text: str) -> str:
    """Return the file header: the text before the first ``***End_of_Header***``."""
    return text.split("***End_of_Header***", 1)[0]


def _header_value(text: str, tag: str) -> str:
    """Return the text after ``tag`` and one separator on its file-header line ('' if none).

    Read from the text, not from lvm-read, which drops a line of more than two fields (so
    ``Decimal_Separator,,`` when the separator is a comma).
    """
    for line in _file_header(text).splitlines():
        if line.startswith(tag) and len(line) > len(tag) and line[len(tag)] in "\t,":
            return line[len(tag) + 1:].strip(" \t")
    return ""


def _refuse_unstated_decimal_comma(path: Path, lvm: dict[str, Any]) -> None:
    """Refuse a file whose header omits ``Decimal_Separator`` but whose numbers use a comma.

    lvm-read then takes ``.``: a ``Delta_X`` of ``1,000000E-3`` becomes the tuple ``(1,
    0.0)`` and every data cell NaN (empty channels, no rate) instead of an error.
    """
    for i in range(int(lvm.get("Segments", 0))):
        seg = lvm.get(i)
        if not isinstance(seg, dict):
            continue
        for key in ("Delta_X", "X0"):
            if any(isinstance(v, tuple) for v in seg.get(key, [])):
                raise RecordError(
                    f"{path}: LVM segment {i + 1}: {key} is written with a decimal comma but "
                    "the header has no 'Decimal_Separator' line (lvm-read then reads '.'); "
                    "add a 'Decimal_Separator' line with ',' to the file header")


def _check_x(x: np.ndarray, dx: float, name: str) -> tuple[float, str]:
    """Irregularity of an X column against ``Delta_X`` and a conflict message (or '')."""
    x = x[np.isfinite(x)]
    if x.size < 2:
        return 0.0, ""
    steps = np.diff(x)
    med = float(np.median(steps))
    # the X values are printed to a few decimals: a step is only known to 10^-decimals
    slack = min(print_resolution(x), 0.5 * dx)
    irregular = float(max(np.max(np.abs(steps - dx)) - slack, 0.0) / dx)
    if not med > 0 or abs(med - dx) > X_STEP_CONFLICT * dx:
        return irregular, (f"the X column of channel {name!r} steps by {med:.6g} s, its Delta_X "
                           f"says {dx:.6g} s")
    return irregular, ""


def print_resolution(x: np.ndarray) -> float:
    """Resolution of numbers printed with a fixed number of decimals (0 if finer than 1e-12).

    The largest ``10^-d`` (d = 0..12) of which every value is a whole multiple, to the
    rounding of the floats themselves (absolute times, 1.7e9 s printed to 1 µs, are known to
    about 1e-7 s, not to a millionth of their size).
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    eps = np.finfo(float).eps
    for d in range(13):
        q = 10.0 ** -d
        scaled = x / q
        if np.all(np.abs(scaled - np.round(scaled)) <= 1e-6 + 8 * eps * np.abs(scaled)):
            return q
    return 0.0
