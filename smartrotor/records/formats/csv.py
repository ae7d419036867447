"""Reader of CSV records: a time column and one column per channel.

Accepted variants (``data/raw/README.md``):

- **Header**: one row of column names, each optionally followed by its unit in square brackets
  or parentheses (``Hall [V]``, ``t (s)``); lines starting with ``#`` before it are comments.
  A second header row holding only units (``s, V, mV``) is read as the units.
- **Time column**: the first column named ``time``, ``t`` or ``zeit`` (any case), with its unit
  in brackets (``time [ms]``, ``t (s)``) or as a suffix (``time_s``, ``time_ms``, ``t_us``).
  Without a unit (``Time``) seconds are assumed and the channel says so (``time_unit_assumed``;
  the pipeline then checks the rate against the run sheet or campaign).
- **Delimiter** ``,``, ``;``, Tab or ``|``, named by an Excel ``sep=;`` first line or
  detected from the header and the first rows;
  fields may be quoted (``"Load, axial [N]"``); **decimal comma** (``0,5;1,25``) detected when
  the delimiter is not a comma (a quoted ``"1,250"`` beside the delimiter ``,`` is refused: a
  decimal comma or a thousands separator?).
- **Text**: UTF-8 (with or without byte-order mark), UTF-16 with its byte-order mark, else
  Windows-1252; a binary file (NUL bytes) is refused.
- Unnamed empty columns at the end (``a,b,,``) are dropped; a column with a non-numeric cell
  (``#N/A``, a column of text) is listed but holds no samples, and is refused only if mapped.
- A file that does not end with an end of line was cut: the last row is dropped and the record
  says so (note ``truncated_last_line``); a row with the wrong number of fields elsewhere is
  refused, naming its line.
"""

from __future__ import annotations

import csv as _csv
import io
import re
from pathlib import Path

import numpy as np

from smartrotor.errors import InputError, RecordError
from smartrotor.records.formats.lvm import print_resolution
from smartrotor.records.record import ChannelInfo, Record
from smartrotor.records.registry import register_format
from smartrotor.records.text import UTF16_BOMS, decode_text
from smartrotor.units import convert

_HEADER = re.compile(r"^\s*(?P<name>.*?)\s*(?:[\[(](?P<unit>[^\])]*)[\])])?\s*$")
_TIME_NAMES = {"time", "t", "zeit"}
_TIME_SUFFIX = re.compile(r"^(?P<name>time|t|zeit)[ _-](?P<unit>s|sec|secs|seconds|ms|msec|us|"
                          r"µs|μs|usec|ns|min)$", re.IGNORECASE)
_DELIMITERS = ("\t", ";", ",", "|")
#: a number written with a '.' (a decimal point, or a thousands separator: 1.380, -0.5e3)
_DOT_NUMBER = re.compile(r"^\s*[-+]?[\d.,]*\.[\d.,]*(?:[eE][-+]?\d+)?\s*$")
_SEP_LINE = re.compile(r'^\s*"?sep=(?P<d>[\t;,|])"?[\t;,|]*\s*$', re.IGNORECASE)
_DECIMAL_COMMA = re.compile(r"^\s*[-+]?\d*,\d+(?:[eE][-+]?\d+)?\s*$")
_TIME_UNITS = {"sec": "s", "secs": "s", "seconds": "s", "msec": "ms", "usec": "us", "µs": "us",
               "μs": "us"}


def split_header(cell: str) -> tuple[str, str]:
    """Split a header cell ``'name [unit]'`` into ``(name, unit)`` (unit ``''`` when absent)."""
    cell = cell.strip().strip('"').strip()
    match = _HEADER.match(cell)
    if match is None:  # pragma: no cover - the pattern matches any string
        return cell.strip(), ""
    return match["name"], (match["unit"] or "").strip()


def time_column(names: list[str], units: list[str]) -> tuple[int, str, bool] | None:
    """``(index, unit, assumed)`` of the time column, or None.

    ``assumed`` is True when the header gives no unit and seconds are taken.
    """
    for i, (name, unit) in enumerate(zip(names, units, strict=True)):
        low = name.strip().lower()
        if low in _TIME_NAMES:
            # 'Sec', 'SECONDS': the word aliases in any case ('mS' stays siemens, refused)
            return (i, _TIME_UNITS.get(unit.lower(), unit), False) if unit else (i, "s", True)
        m = _TIME_SUFFIX.match(name.strip())
        if m and not unit:
            u = m["unit"]
            return i, _TIME_UNITS.get(u.lower(), u), False
    return None


def _split(line: str, delimiter: str) -> list[str]:
    """Fields of one line: split at the delimiter outside double quotes (RFC 4180)."""
    if '"' not in line:
        return line.split(delimiter)
    try:
        return next(_csv.reader([line], delimiter=delimiter, quotechar='"'))
    except (_csv.Error, StopIteration):  # pragma: no cover - a stray NUL or the like
        return line.split(delimiter)


def _fields(line: str, delimiter: str) -> list[str]:
    return [c.strip().strip('"') for c in _split(line, delimiter)]


def detect_delimiter(lines: list[str]) -> str:
    """Return the delimiter that splits the header and first rows into as many fields (≥ 2)."""
    sample = lines[: min(len(lines), 21)]
    for d in _DELIMITERS:
        counts = {len(_split(ln, d)) for ln in sample}
        if len(counts) == 1 and counts.pop() >= 2:
            return d
    for d in _DELIMITERS:  # a ragged sample: the delimiter of the header
        if len(_split(sample[0], d)) >= 2:
            return d
    return ","


@register_format("csv", (".csv",),
                 "CSV with a header row `name [unit]` and a time column (`time [ms]`, `t (s)`, "
                 "`time_s`, `Time`): delimiter `,`/`;`/Tab and decimal comma detected, rate "
                 "from the time steps")
def read_csv(path: str | Path) -> Record:
    """Read a CSV record into a :class:`Record`.

    The sample rate is the inverse of the mean time step; the largest relative deviation of a
    step from it, less the print resolution of the time column, is kept as the channels'
    ``time_irregularity`` for the quality checks.

    Raises
    ------
    RecordError
        If there is no time column, a non-numeric cell, a row of the wrong width, a time column
        that does not increase, or fewer than two samples (naming the file, line and column).
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise RecordError(f"{path}: not a readable CSV file ({exc})") from exc
    if not raw.startswith(UTF16_BOMS) and b"\x00" in raw[:4096]:
        kind = " (a TDMS file: rename it .tdms)" if raw.startswith(b"TDSm") else ""
        raise RecordError(f"{path}: a binary file, not CSV text{kind}")
    text, encoding = decode_text(raw)
    notes: list[str] = []
    if encoding == "cp1252":
        notes.append(f"text_encoding: {path.name} is not UTF-8; decoded as Windows-1252")
    raw_lines = text.splitlines()
    numbered = [(i + 1, ln) for i, ln in enumerate(raw_lines)]
    while numbered and (not numbered[0][1].strip() or numbered[0][1].lstrip().startswith("#")):
        numbered.pop(0)
    numbered = [(i, ln) for i, ln in numbered if ln.strip()]
    if not numbered:
        raise RecordError(f"{path}: empty CSV file")
    if text and not text.endswith(("\n", "\r")) and len(numbered) > 1:
        i, last = numbered.pop()
        notes.append(f"truncated_last_line: {path.name} does not end with an end of line (the "
                     f"file was cut); its last row (line {i}) {last[:40]!r} is dropped")
    sep = _SEP_LINE.match(numbered[0][1])
    if sep:     # Excel's 'sep=;' first line names the delimiter
        numbered.pop(0)
        if not numbered:
            raise RecordError(f"{path}: empty CSV file (a 'sep=' line only)")
    delimiter = sep["d"] if sep else detect_delimiter([ln for _, ln in numbered])
    header = _fields(numbered[0][1], delimiter)
    parsed = [split_header(c) for c in header]
    names = [n for n, _ in parsed]
    units = [u for _, u in parsed]
    rows = numbered[1:]
    if rows and not any(u for u in units):
        cells = _fields(rows[0][1], delimiter)
        if len(cells) == len(names) and all(_is_unit_cell(c) for c in cells):
            units = [c.strip("[]() ") for c in cells]
            rows = rows[1:]
    # with the delimiter ',' a cell holds a comma only if it was quoted: "1,250" may be a
    # decimal comma or a thousands separator, and is refused (non-numeric) rather than guessed
    comma = delimiter != "," and any(_DECIMAL_COMMA.match(c) for _, ln in rows[:50]
                                     for c in _fields(ln, delimiter))
    # every cell a number, no quotes: numpy's C parser (the usual record, ~10x faster)
    data = _fast_samples(rows, delimiter, len(names), comma)
    unreadable: dict[int, str] = {}
    if data is None:
        table = [(i, _fields(ln, delimiter)) for i, ln in rows]
        # unnamed columns at the end whose cells are all empty: 'a,b,,' from a spreadsheet
        n = len(names)
        while n > 1 and not names[n - 1] and not units[n - 1] and all(
                len(cells) == len(names) and not cells[n - 1] for _, cells in table):
            n -= 1
        if n < len(names):
            names, units, header = names[:n], units[:n], header[:n]
            table = [(i, cells[:n]) for i, cells in table]
        for i, cells in table:
            if len(cells) != len(names):
                raise RecordError(f"{path} line {i}: {len(cells)} fields, the header has "
                                  f"{len(names)} (delimiter {delimiter!r})")
    found = time_column(names, units)
    if found is None:
        raise RecordError(f"{path}: no time column (a column named 'time', 't', 'time [ms]', "
                          f"'time_s' ...) in the header {header}")
    tcol, t_unit, assumed = found
    if len(set(names)) != len(names):
        dupes = sorted({n for n in names if names.count(n) > 1})
        raise RecordError(f"{path}: column name(s) {dupes} repeated in the header")
    if len(rows) < 2:
        raise RecordError(f"{path}: expected at least 2 rows of samples, got {len(rows)}")
    if comma:
        notes.append(f"decimal_comma: {path.name} uses a decimal comma")
    if data is None:
        data, unreadable = _to_array(path, table, names, comma)
    if tcol in unreadable:
        raise RecordError(f"{path} {unreadable[tcol]}")
    try:
        t = np.asarray(convert(data[:, tcol], t_unit, "s"), dtype=float)
    except InputError as exc:
        raise RecordError(f"{path}: time column {header[tcol]!r}: {exc}") from exc
    if not np.all(np.isfinite(t)):
        raise RecordError(f"{path}: time column {header[tcol]!r} has blank or non-finite values")
    steps = np.diff(t)
    if np.any(~(steps > 0)):
        first = int(np.flatnonzero(~(steps > 0))[0])
        raise RecordError(f"{path} line {rows[first + 1][0]}: time column {header[tcol]!r} "
                          f"is not increasing ({t[first]:.9g} s, then {t[first + 1]:.9g} s)")
    # the mean step: times printed with few decimals (0.3, 0.4, 0.3 ms at 3 kHz) have a
    # median step that is off by the print resolution, their mean step is not
    step = float((t[-1] - t[0]) / (t.size - 1))
    # a step is only known to the print resolution of the column (as for LVM X columns)
    res = float(np.diff(convert(np.array([0.0, print_resolution(data[:, tcol])]), t_unit,
                                "s"))[0])
    slack = min(res, 0.5 * step)
    irregular = float(max(np.max(np.abs(steps - step)) - slack, 0.0) / step)
    if assumed and step < 1e-6:
        raise RecordError(f"{path}: time column {header[tcol]!r} has no unit; read as seconds it "
                          f"steps by {step:.3g} s ({1.0 / step:.3g} Hz): if it holds days "
                          "(spreadsheet serial dates) or another unit, name the unit in the "
                          "header (e.g. 'time [ms]')")
    source = f"time column {header[tcol]!r}" + (" (seconds assumed)" if assumed else "")
    channels, info = {}, {}
    for i, name in enumerate(names):
        if i == tcol:
            continue
        if i in unreadable:     # listed, and refused only if a campaign maps it
            info[name] = ChannelInfo(key=name, name=name, unit=units[i], kind="text",
                                     n_samples=int(data.shape[0]), unsupported=unreadable[i])
            continue
        channels[name] = data[:, i]
        info[name] = ChannelInfo(key=name, name=name, unit=units[i], rate_hz=1.0 / step,
                                 t0_s=float(t[0]), n_samples=int(data.shape[0]),
                                 time_source=source, time_irregularity=irregular,
                                 time_unit_assumed=assumed,
                                 kind="signal" if np.any(np.isfinite(data[:, i])) else "empty")
    if not channels and unreadable:
        raise RecordError(f"{path} {next(iter(unreadable.values()))}")
    if not channels:
        raise RecordError(f"{path}: no channel besides the time column")
    return Record.build(path, "csv", channels, info, notes)


def _is_unit_cell(cell: str) -> bool:
    c = cell.strip()
    if not c:
        return True
    try:
        float(c.replace(",", "."))
    except ValueError:
        return bool(re.fullmatch(r"[\[(]?[A-Za-zµμ°%/*^.\-0-9 ]{1,16}[\])]?", c))
    return False


def _fast_samples(rows: list[tuple[int, str]], delimiter: str, width: int,
                  comma: bool) -> np.ndarray | None:
    """Every row as floats by numpy's parser, or None where the general path must judge.

    Taken only when no line holds a quote, every line has ``width`` fields, and (with a decimal
    comma) no line holds a '.': then every cell must be a number, or the parse fails and the
    general path names the cell.  The same numbers as the general path (both parse decimal
    text to the nearest double).
    """
    lines = [ln for _, ln in rows]
    if not lines or any('"' in ln or ln.count(delimiter) != width - 1 for ln in lines):
        return None
    body = "\n".join(lines)
    if comma:
        if "." in body:
            return None
        body = body.replace(",", ".")
    try:
        data = np.loadtxt(io.StringIO(body), delimiter=delimiter, dtype=float, ndmin=2,
                          comments=None)
    except ValueError:
        return None
    return data if data.shape == (len(lines), width) else None


def _to_array(path: Path, table: list[tuple[int, list[str]]], names: list[str],
              comma: bool) -> tuple[np.ndarray, dict[int, str]]:
    """Return the samples, column by column, and why a column cannot be read (index -> why).

    A column with a non-numeric cell (an Excel ``#N/A``, a marker column of text) is not
    samples: it is listed with the line and value, and refused only if a campaign maps it.
    """
    if comma:
        # with a decimal comma, a '.' in a number is a thousands separator ('1.380' = 1380) or a
        # decimal point: 1.380 was read as 1.38 beside -883 read right (a thrust 3.7 times too
        # low); and a decimal point anywhere says the commas may be thousands separators
        # ('1,380' rpm beside '12.5'), so the whole file is refused
        for i, row in table:
            for name, c in zip(names, row, strict=True):
                if "." in c and _DOT_NUMBER.match(c):
                    raise RecordError(
                        f"{path} line {i}: column {name!r}: {c!r} has a '.' in a file with "
                        "decimal commas (a thousands separator, or a decimal point?); write the "
                        "numbers without thousands separators")
    cells = [[(c.replace(",", ".") if comma else c) or "nan" for c in row] for _, row in table]
    try:             # the whole table at once where every cell is a number (the usual file)
        return np.array(cells, dtype=float), {}
    except ValueError:
        pass
    lines = [i for i, _ in table]
    data = np.full((len(cells), len(names)), np.nan)
    unreadable: dict[int, str] = {}
    for j, name in enumerate(names):
        column = [row[j] for row in cells]
        try:
            data[:, j] = np.array(column, dtype=float)
        except ValueError:
            for i, c in zip(lines, column, strict=True):
                try:
                    float(c)
                except ValueError:
                    hint = (" (a comma in a number: decimal comma or thousands separator? Use "
                            "';' as the delimiter with a decimal comma)"
                            if _DECIMAL_COMMA.match(c) or re.fullmatch(r"[-+]?[\d,]+(\.\d+)?", c)
                            and "," in c else "")
                    unreadable[j] = f"line {i}: column {name!r}: non-numeric value {c!r}{hint}"
                    break
    return data, unreadable
