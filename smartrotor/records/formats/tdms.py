"""Reader of LabVIEW TDMS records (through npTDMS).

Every group and channel is read as npTDMS gives it (``channel[:]``: DAQmx raw data scaled by
the file's scalers, integer and boolean types as numbers).  Each channel keeps its own rate and
start:

- ``wf_increment`` [s] → rate, ``wf_start_offset`` [s] → start, ``wf_start_time`` → absolute
  start (a decimated group of TDMS streaming has its own, larger ``wf_increment``);
- a channel without ``wf_increment`` takes its rate from a time channel of its own group of the
  same length: a timestamp channel, or a channel named ``time``/``t`` with a time unit;
- timestamp channels are kept as POSIX seconds [s] (kind ``timestamp``);
- string channels are listed (kind ``text``) but hold no samples.

Units: the channel's ``unit_string`` property, else DAQmx's ``NI_UnitDescription``.

Refused or marked, rather than read wrongly: two channels with one ``group/channel`` key, a
scaling type npTDMS does not apply (kind ``text``, :attr:`ChannelInfo.unsupported`), a
``wf_xunit_string`` other than ``s`` (no rate), a unitless time channel (seconds assumed, and
said); a cut last segment is read as npTDMS reads it (note ``truncated_file``).  A
``.tdms_index`` file beside the record is not read: the metadata come from the record itself.
The waveform timing is checked segment by segment (:mod:`.tdms_segments`): a later segment
that restarts a channel elsewhere, or changes its ``wf_increment``, is a second acquisition
appended to the file, refused as a time-base conflict; a channel starts at its first
declared ``wf_start_time``.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor.errors import RecordError
from smartrotor.records.record import ChannelInfo, Record
from smartrotor.records.registry import register_format

_TIME_NAMES = {"time", "t", "zeit", "timestamp", "time stamp"}
_LEAD_IN = b"TDSm"
_LEAD_IN_SIZE = 28  # tag, ToC mask, version, next-segment and raw-data offsets


def _unit(props: dict[str, Any]) -> str:
    for key in ("unit_string", "NI_UnitDescription"):
        value = props.get(key)
        if value is not None and str(value).strip():
            return str(value).strip()
    return ""


def _iso(value: Any) -> str:
    if value is None:
        return ""
    try:
        return str(np.datetime64(value, "ns"))
    except (TypeError, ValueError):
        return str(value)


def _is_time(value: Any) -> bool:
    """Tell whether a ``wf_start_time`` property reads as a time (``np.datetime64``)."""
    try:
        return not np.isnat(np.datetime64(value, "ns"))
    except (TypeError, ValueError):
        return False


def _steps(t: np.ndarray) -> tuple[float, float]:
    """Rate [Hz] and irregularity of a time vector [s] (NaN rate if not increasing)."""
    t = np.asarray(t, dtype=float)
    t = t[np.isfinite(t)]
    if t.size < 2:
        return math.nan, 0.0
    steps = np.diff(t)
    step = float(np.median(steps))
    if not step > 0:
        return math.nan, 0.0
    return 1.0 / step, float(np.max(np.abs(steps - step)) / step)


@register_format("tdms", (".tdms",),
                 "LabVIEW TDMS through npTDMS: every group/channel (DAQmx raw data scaled), "
                 "rate and start per channel from `wf_increment`/`wf_start_offset` or a time "
                 "channel of the group, unit from `unit_string`")
def read_tdms(path: str | Path) -> Record:
    """Read a TDMS file into a :class:`Record` (channels keyed ``group/channel``).

    Raises
    ------
    RecordError
        If the file cannot be parsed or has no channel.
    """
    path = Path(path)
    with _NptdmsWarnings() as warned:
        tdms = _open(path, warned)
        channels, info, notes = _read_channels(path, tdms, warned)
    info = _segment_timing(path, info)
    if not channels:
        unread = [f"{k!r} ({i.unsupported or 'text'})" for k, i in info.items()]
        what = f": {', '.join(unread)}" if unread else " (no channel at all)"
        raise RecordError(f"{path}: TDMS file has no numeric channel{what}")
    return Record.build(path, "tdms", channels, info, notes)


class _NptdmsWarnings(logging.Handler):
    """Collect the warnings npTDMS logs while a file is read (a cut file, a scaling it skips)."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:  # noqa: D102 - logging API
        self.messages.append(record.getMessage())

    def take(self) -> list[str]:
        """Return the messages logged since the last call, and forget them."""
        out, self.messages = self.messages, []
        return out

    def __enter__(self) -> _NptdmsWarnings:
        logging.getLogger("nptdms").addHandler(self)
        return self

    def __exit__(self, *exc: object) -> None:
        logging.getLogger("nptdms").removeHandler(self)


def _open(path: Path, warned: _NptdmsWarnings) -> Any:
    """Open ``path`` with npTDMS, refusing what is not a (complete enough) TDMS file."""
    from nptdms import TdmsFile

    try:
        with path.open("rb") as fh:
            head = fh.read(4)
    except OSError as exc:
        raise RecordError(f"{path}: not readable ({exc})") from exc
    if not head:
        raise RecordError(f"{path}: empty file (0 bytes), not a TDMS file")
    size = path.stat().st_size
    if head != _LEAD_IN:
        kind = " (a TDMS index file)" if head == b"TDSh" else ""
        raise RecordError(f"{path}: not a TDMS file{kind}: it does not start with the TDMS "
                          f"lead-in tag 'TDSm' (first bytes {head!r})")
    if size < _LEAD_IN_SIZE:
        raise RecordError(f"{path}: TDMS file cut short: {size} bytes, less than the "
                          f"{_LEAD_IN_SIZE}-byte lead-in of its first segment")
    try:
        # from an open file, so that npTDMS does not take the metadata from a '.tdms_index'
        # beside it: an index left from an earlier file of that name describes another file
        with path.open("rb") as fh:
            tdms = TdmsFile.read(fh)
    except Exception as exc:  # npTDMS raises several types for corrupt files
        raise RecordError(f"{path}: not a readable TDMS file ({type(exc).__name__}: "
                          f"{exc})") from exc
    for message in warned.messages:
        if message.startswith("Last segment metadata is incomplete") and not any(
                True for g in tdms.groups() for _ in g.channels()):
            raise RecordError(f"{path}: TDMS file cut short: the metadata of its first "
                              "segment is incomplete, it holds no channel")
    return tdms


def _file_notes(path: Path, messages: list[str]) -> list[str]:
    """Reader notes from npTDMS's warnings about the file as a whole (a cut last segment)."""
    notes = []
    if any(m.startswith("Last segment metadata is incomplete") for m in messages):
        notes.append(f"truncated_file: {path.name} was cut: the metadata of its last segment "
                     "is incomplete, that segment is not read (npTDMS)")
    if any(m.startswith("Last segment of file has less data") for m in messages):
        notes.append(f"truncated_file: {path.name} was cut: its last segment holds less data "
                     "than its lead-in says; the samples present are read (npTDMS)")
    return notes


def _read_channels(path: Path, tdms: Any, warned: _NptdmsWarnings
                   ) -> tuple[dict[str, np.ndarray], dict[str, ChannelInfo], list[str]]:
    """Every channel of an open TDMS file: samples, what the file says of each, notes."""
    channels: dict[str, np.ndarray] = {}
    info: dict[str, ChannelInfo] = {}
    notes: list[str] = _file_notes(path, warned.take())
    origin: dict[str, tuple[str, str]] = {}
    relative: dict[str, np.ndarray] = {}  # timestamp channels: seconds from their first
    for group in tdms.groups():
        members = []
        for ch in group.channels():
            key = f"{group.name}/{ch.name}"
            if key in origin:
                other = origin[key]
                raise RecordError(
                    f"{path}: channel key {key!r} is both group {other[0]!r} channel "
                    f"{other[1]!r} and group {group.name!r} channel {ch.name!r}; the two "
                    "cannot be told apart (rename a group or channel)")
            origin[key] = (group.name, ch.name)
            props = dict(ch.properties)
            try:
                raw = ch[:]
            except KeyError as exc:   # npTDMS looks up the scaling chain's properties
                what = exc.args[0] if exc.args else ""
                missing = (f"scale {what} of its NI scaling chain is not defined"
                           if isinstance(what, int) else
                           f"its NI scaling lacks the property {what!r}")
                raise RecordError(f"{path}: channel {key!r}: data not readable: {missing} "
                                  "(npTDMS cannot scale it)") from exc
            except Exception as exc:
                raise RecordError(f"{path}: channel {key!r}: data not readable "
                                  f"({type(exc).__name__}: {exc})") from exc
            skipped = [m for m in warned.take() if m.startswith("Unsupported scale type")]
            skipped += _unsupported_scaling(props, group.properties, tdms.properties)
            raw = np.asarray(raw)
            kind, unit = "signal", _unit(props)
            if skipped:
                info[key] = ChannelInfo(
                    key=key, name=ch.name, group=group.name, unit=unit, kind="text",
                    n_samples=int(raw.size),
                    unsupported=f"{skipped[0]} (npTDMS gives the raw, unscaled values)")
                notes.append(f"unsupported_scaling: channel {key!r}: {skipped[0]}; not read")
                continue
            if np.issubdtype(raw.dtype, np.datetime64):
                kind, unit = "timestamp", "s"
                ns = raw.astype("datetime64[ns]").astype(np.int64)
                nat = np.isnat(raw)
                values = ns / 1e9  # POSIX seconds
                first = ns[~nat][0] if np.any(~nat) else 0
                relative[key] = (ns - first) / 1e9  # from integers: no rounding of 1e18 ns
                values[nat] = relative[key][nat] = math.nan
            elif raw.dtype.kind in "biuf":
                values = raw.astype(float)
            else:
                what = "complex samples" if raw.dtype.kind == "c" else "text, not samples"
                if raw.dtype.kind == "c":
                    notes.append(f"complex_channel: channel {key!r} is complex; not read")
                info[key] = ChannelInfo(key=key, name=ch.name, group=group.name, unit=unit,
                                        kind="text", n_samples=int(raw.size),
                                        unsupported=what if raw.dtype.kind == "c" else "")
                continue
            if values.size == 0:
                kind = "empty"
            rate, source, irregular, conflict = math.nan, "", 0.0, ""
            inc = _finite(props.get("wf_increment"))
            xproblem = _x_unit_problem(props.get("wf_xunit_string"))
            if xproblem:
                conflict, source = xproblem, "wf_xunit_string"
            elif math.isfinite(inc) and inc > 0:
                rate, source = 1.0 / inc, "wf_increment"
            elif kind == "timestamp":
                rate, irregular = _steps(relative[key])
                source = "timestamps"
            offset = props.get("wf_start_offset", 0.0)
            t0 = _finite(offset or 0.0)
            if not math.isfinite(t0):
                # a start that is not a number was read as 0, silently shifting the channel
                conflict = conflict or (f"wf_start_offset {offset!r} of channel {ch.name!r} is "
                                        "not a finite number of seconds")
                t0 = 0.0
            stamp = props.get("wf_start_time")
            start = _iso(stamp)
            if stamp is not None and not _is_time(stamp):
                conflict = conflict or (f"wf_start_time {stamp!r} of channel {ch.name!r} is not "
                                        "a time")
            if kind == "timestamp" and np.any(~np.isnat(raw)):
                start = _iso(raw[~np.isnat(raw)][0])
            channels[key] = values
            info[key] = ChannelInfo(key=key, name=ch.name, group=group.name, unit=unit,
                                    rate_hz=rate, t0_s=t0, n_samples=int(values.size),
                                    time_source=source, time_irregularity=irregular, kind=kind,
                                    start_time=start, rate_conflict=conflict)
            members.append(key)
        _rates_from_time_channel(members, channels, info, relative)
    notes += _file_notes(path, warned.take())
    return channels, info, list(dict.fromkeys(notes))


def _object_path(group: str, channel: str) -> str:
    """Return the TDMS object path of a channel, ``/'group'/'channel'`` (quotes doubled)."""
    return "/'{}'/'{}'".format(group.replace("'", "''"), channel.replace("'", "''"))


#: the least tolerance [s] of a restated start: writers that store microseconds (numpy's
#: datetime64[us], Python's datetime) put each chunk's start up to 0.5 us off its samples
_START_TOLERANCE = 1e-6


def _segment_timing(path: Path, info: dict[str, ChannelInfo]) -> dict[str, ChannelInfo]:
    """Check each channel's waveform timing segment by segment (npTDMS keeps the last values).

    A later segment may declare ``wf_start_time`` / ``wf_start_offset`` again: the start of its
    own samples (continuous logging), or the first start restated -- both one record.  Any
    other start, or another ``wf_increment``, is a second acquisition appended to the file
    (LabVIEW's "open or create" and another write): its samples would be spliced to the first's
    as one record, so the channel gets a time-base conflict naming the segment.  Declarations
    with no samples between them (a segment of properties only) are one declaration, the last
    value counting.  A channel starts at its first declared start, less the samples it had
    before it (npTDMS gives its last).
    """
    from dataclasses import replace

    from smartrotor.records.formats.tdms_segments import waveform_declarations

    found = waveform_declarations(path)
    if not found:
        return info
    out = dict(info)
    for key, inf in info.items():
        decls = found.get(_object_path(inf.group, inf.name), [])
        if not decls or inf.kind not in ("signal", "empty"):
            continue
        rate_inc = 1.0 / inf.rate_hz if inf.rate_hz > 0 else math.nan
        conflict, ref, inc = _timing_of(inf.name, decls, rate_inc)
        start, t0 = inf.start_time, inf.t0_s
        if ref is not None:
            stamp, offset, n = ref
            if stamp is not None:
                start = stamp.shifted_iso(-n * inc if math.isfinite(inc) else 0.0)
            if math.isfinite(offset):
                t0 = offset
        out[key] = replace(inf, start_time=start, rate_conflict=inf.rate_conflict or conflict,
                           t0_s=t0)
    return out


def _timing_of(name: str, decls: list, fallback_inc: float) -> tuple[str, Any, float]:
    """Conflict ("" if none), first start ``(stamp, offset, samples before)``, increment."""
    from smartrotor.records.formats.tdms_segments import Stamp

    groups: list[tuple[int, int, dict]] = []         # (samples before, segment, values)
    for d in decls:                                  # no samples in between: one declaration
        if groups and groups[-1][0] == d.samples_before:
            groups[-1] = (d.samples_before, d.segment, {**groups[-1][2], **d.values})
        else:
            groups.append((d.samples_before, d.segment, dict(d.values)))
    inc = math.nan
    stamp, offset = None, 0.0
    ref = None
    for n, segment, values in groups:
        if "wf_increment" in values:
            new = _finite(values["wf_increment"])
            if math.isfinite(inc) and not math.isclose(new, inc, rel_tol=1e-9):
                return (f"wf_increment changes from {inc:g} s to {new:g} s at sample {n} "
                        f"(segment {segment + 1}): two acquisitions in one file, not one record "
                        "(split the file)"), ref, inc
            inc = new
        if not {"wf_start_time", "wf_start_offset"} & set(values):
            continue
        if "wf_start_time" in values:
            stamp = values["wf_start_time"] if isinstance(values["wf_start_time"], Stamp) \
                else None
        if "wf_start_offset" in values:
            offset = _finite(values["wf_start_offset"] or 0.0)
        if ref is None:
            ref = (stamp, offset, n)
            continue
        step = inc if math.isfinite(inc) else fallback_inc
        if not math.isfinite(step) or (stamp is None) != (ref[0] is None) \
                or not math.isfinite(offset + ref[1]):
            continue
        shift = (stamp.minus(ref[0]) if stamp is not None else 0.0) + offset - ref[1]
        since = n - ref[2]                           # samples since the first start
        late = shift - since * step
        tol = max(0.5 * step, _START_TOLERANCE)
        if abs(shift) > tol and abs(late) > tol:
            return (f"segment {segment + 1} restarts channel {name!r} {late:+.6g} s from where "
                    f"its {since} samples since its first start end (a new wf_start_time or "
                    "wf_start_offset): two acquisitions appended to one file, not one record "
                    "(split the file)"), ref, inc
    return "", ref, inc if math.isfinite(inc) else fallback_inc


#: the NI_Scale[i]_Scale_Type values npTDMS applies (nptdms.scaling); it returns the raw,
#: unscaled values of a channel with any other
_NPTDMS_SCALES = frozenset({"Polynomial", "Linear", "RTD", "Strain", "Table", "Thermistor",
                            "Thermocouple", "Add", "Subtract", "AdvancedAPI"})


def _unsupported_scaling(*levels: Any) -> list[str]:
    """Scale types npTDMS would skip for a channel (its properties, its group's, the file's).

    npTDMS takes the scaling of the first of the channel, group and file properties that
    declares one (``NI_Number_Of_Scales`` > 0, ``NI_Scaling_Status`` not ``scaled``).
    """
    for props in levels:
        props = dict(props or {})
        try:
            n = int(props.get("NI_Number_Of_Scales", 0) or 0)
        except (TypeError, ValueError):
            n = 0
        if n <= 0 or props.get("NI_Scaling_Status", "unscaled") == "scaled":
            continue
        types = [props.get(f"NI_Scale[{i}]_Scale_Type") for i in range(n)]
        bad = [str(t) for t in types if t is not None and str(t) not in _NPTDMS_SCALES]
        return [f"Unsupported scale type: {t}" for t in bad[:1]]
    return []


def _finite(value: Any) -> float:
    """Return a property as a float (NaN when absent or not a number)."""
    try:
        return float(value) if value is not None else math.nan
    except (TypeError, ValueError):
        return math.nan


def _x_unit_problem(xunit: Any) -> str:
    """Why ``wf_xunit_string`` keeps ``wf_increment`` from being a sample interval [s] ('' if not).

    LabVIEW writes ``s`` for time waveforms; a spectrum saved as a waveform has ``Hz``, and its
    ``wf_increment`` is a frequency step.  Any other unit is refused rather than guessed.
    """
    text = "" if xunit is None else str(xunit).strip()
    if text in ("", "s"):
        return ""
    return (f"its wf_xunit_string is {text!r}, not 's': wf_increment is not a sample interval "
            "in seconds (only time waveforms in seconds are read)")


def _rates_from_time_channel(keys: list[str], channels: dict[str, np.ndarray],
                             info: dict[str, ChannelInfo],
                             relative: dict[str, np.ndarray]) -> None:
    """Give the channels of a group without ``wf_increment`` the rate of its time channel."""
    from dataclasses import replace

    from smartrotor.units import conversion

    def time_seconds(key: str) -> np.ndarray | None:
        inf = info[key]
        if inf.kind == "timestamp":
            return relative[key] if channels[key].size else None
        if inf.name.strip().lower() in _TIME_NAMES:
            try:
                scale, offset = conversion(inf.unit or "s", "s")
            except Exception:  # not a time unit
                return None
            return channels[key] * scale + offset
        return None

    clocks = [(k, t) for k in keys if (t := time_seconds(k)) is not None]
    for key in keys:
        inf = info[key]
        if math.isfinite(inf.rate_hz) or inf.kind != "signal":
            continue
        clock = next(((k, t) for k, t in clocks if k != key and t.size == channels[key].size),
                     None)
        if clock is None:
            continue
        rate, irregular = _steps(clock[1])
        t0 = float(clock[1][0]) if info[clock[0]].kind != "timestamp" else 0.0
        # a time channel without a unit is taken in seconds, and says so (as a CSV 'Time')
        assumed = info[clock[0]].kind != "timestamp" and not info[clock[0]].unit
        info[key] = replace(inf, rate_hz=rate, t0_s=t0, time_irregularity=irregular,
                            time_source=f"time channel {clock[0]!r}"
                                        + (" (seconds assumed)" if assumed else ""),
                            time_unit_assumed=assumed, start_time=info[clock[0]].start_time)
