"""The waveform properties of every segment of a TDMS file, where npTDMS keeps only the last.

A TDMS object's properties may be written again in any later segment; npTDMS (and the TDMS
model) keeps the last value.  For the waveform timing that hides what matters: a file to which a
second acquisition was appended (LabVIEW's TDMS Open "open or create" and another TDMS Write)
declares a new ``wf_start_time`` in its later segments, and npTDMS joins the samples as one
record.  This module walks the segments' metadata (NI, "TDMS File Format Internal Structure":
lead-in, object list, raw-data indexes, properties) and gives, per channel, every declaration of
``wf_start_time``, ``wf_start_offset`` and ``wf_increment`` with the number of the channel's
samples before it.  It reads no raw data.

Files it cannot walk (DAQmx raw data, whose indexes it does not decode; a data type of unknown
size; a corrupt header) give None: the caller then has only npTDMS's values.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

_LEAD_IN = 28
_META, _NEW_LIST, _RAW, _BIG_ENDIAN, _DAQMX = 1 << 1, 1 << 2, 1 << 3, 1 << 6, 1 << 7
_NO_DATA, _SAME_INDEX = 0xFFFFFFFF, 0x00000000
_DAQMX_INDEXES = (0x00001269, 0x00001369)
_STRING, _TIMESTAMP = 0x20, 0x44
#: sizes [bytes] of the fixed-size TDMS data types (tdsDataType)
_SIZES = {1: 1, 2: 2, 3: 4, 4: 8, 5: 1, 6: 2, 7: 4, 8: 8, 9: 4, 10: 8, 0x19: 4, 0x1A: 8,
          0x21: 1, _TIMESTAMP: 16, 0x08000C: 8, 0x10000D: 16}
_FORMATS = {1: "b", 2: "h", 3: "i", 4: "q", 5: "B", 6: "H", 7: "I", 8: "Q", 9: "f", 10: "d",
            0x19: "f", 0x1A: "d", 0x21: "?"}
#: the waveform properties followed
WAVEFORM = ("wf_start_time", "wf_start_offset", "wf_increment")


@dataclass(frozen=True)
class Stamp:
    """A TDMS timestamp, exactly: whole seconds since 1904-01-01 UTC and 2^-64 fractions.

    Kept as integers, so that starts of MHz records compare to the sample (a ``datetime`` has
    microseconds only) and any value the format can hold is taken (a ``datetime`` ends at 9999).
    """

    seconds: int
    fraction: int

    def minus(self, other: Stamp) -> float:
        """Return ``self - other`` [s]."""
        return (self.seconds - other.seconds) + (self.fraction - other.fraction) / 2.0**64

    def shifted_iso(self, by: float) -> str:
        """ISO time of ``self + by`` seconds, to the nanosecond ("" if numpy cannot hold it)."""
        import numpy as np

        try:
            ns = round((self.fraction / 2.0**64 + by) * 1e9)
            t = (np.datetime64("1904-01-01T00:00:00", "ns")
                 + np.timedelta64(self.seconds, "s") + np.timedelta64(ns, "ns"))
        except (OverflowError, ValueError):
            return ""
        return "" if np.isnat(t) else str(t)


class _Unreadable(Exception):
    """The walk cannot go on (DAQmx data, an unknown type, a cut header)."""


@dataclass
class _Object:
    n_values: int = 0          # values per chunk in the current raw-data index
    size: int = 0              # bytes per chunk
    has_data: bool = False


@dataclass
class Declaration:
    """Waveform properties declared by one segment for one channel.

    Attributes
    ----------
    segment : int
        Index of the segment (0 = first).
    samples_before : int
        The channel's samples in the segments before it.
    values : dict
        The properties of :data:`WAVEFORM` it declares (``wf_start_time`` as a :class:`Stamp`).
    """

    segment: int
    samples_before: int
    values: dict[str, Any] = field(default_factory=dict)


def waveform_declarations(path: str | Path) -> dict[str, list[Declaration]] | None:
    """Every segment's declarations of the waveform properties, per channel path.

    Parameters
    ----------
    path : path
        A TDMS file.

    Returns
    -------
    dict or None
        ``"/'group'/'channel'"`` (the TDMS object path) -> its declarations in file order; None
        when the file cannot be walked (see the module docstring).
    """
    try:
        with Path(path).open("rb") as fh:
            return _walk(fh, Path(path).stat().st_size)
    except (_Unreadable, OSError, struct.error, UnicodeDecodeError, OverflowError):
        return None


def _walk(fh: BinaryIO, size: int) -> dict[str, list[Declaration]]:
    objects: dict[str, _Object] = {}
    order: list[str] = []
    counts: dict[str, int] = {}
    out: dict[str, list[Declaration]] = {}
    position, segment = 0, 0
    while position + _LEAD_IN <= size:
        fh.seek(position)
        lead = fh.read(_LEAD_IN)
        if lead[:4] != b"TDSm":
            raise _Unreadable("no lead-in")
        toc = struct.unpack("<I", lead[4:8])[0]
        e = ">" if toc & _BIG_ENDIAN else "<"
        next_offset, raw_offset = struct.unpack(e + "QQ", lead[12:28])
        if toc & _DAQMX:
            raise _Unreadable("DAQmx raw data")
        data_start = position + _LEAD_IN + raw_offset
        end = size if next_offset == 0xFFFFFFFFFFFFFFFF else min(size, position + _LEAD_IN
                                                                 + next_offset)
        if toc & _NEW_LIST:
            order = []
        if toc & _META:
            for path, props in _read_metadata(fh, e, objects, order):
                wanted = {k: v for k, v in props.items() if k in WAVEFORM}
                if wanted:
                    out.setdefault(path, []).append(
                        Declaration(segment, counts.get(path, 0), wanted))
        if toc & _RAW:
            chunk = sum(objects[p].size for p in order if objects[p].has_data)
            n_chunks = (end - data_start) // chunk if chunk > 0 else 0
            for p in order:
                if objects[p].has_data:
                    counts[p] = counts.get(p, 0) + n_chunks * objects[p].n_values
        if next_offset == 0xFFFFFFFFFFFFFFFF:
            break
        position += _LEAD_IN + next_offset
        segment += 1
    return out


def _read_metadata(fh: BinaryIO, e: str, objects: dict[str, _Object],
                   order: list[str]) -> list[tuple[str, dict[str, Any]]]:
    """Read one segment's object list; update the raw-data indexes and the list in place."""
    (n_objects,) = struct.unpack(e + "I", fh.read(4))
    out = []
    for _ in range(n_objects):
        path = _string(fh, e)
        (index,) = struct.unpack(e + "I", fh.read(4))
        obj = objects.setdefault(path, _Object())
        if index == _NO_DATA:
            obj.has_data = False
        elif index in _DAQMX_INDEXES:
            raise _Unreadable("DAQmx raw-data index")
        elif index != _SAME_INDEX:
            # 'index' is the length of the raw-data index, its own 4 bytes included
            dtype, _dimension, n_values = struct.unpack(e + "IIQ", fh.read(16))
            used = 20
            if dtype == _STRING:
                (total,) = struct.unpack(e + "Q", fh.read(8))
                obj.size, used = total, 28
            elif dtype in _SIZES:
                obj.size = n_values * _SIZES[dtype]
            else:
                raise _Unreadable(f"data type {dtype:#x}")
            if index < used:
                raise _Unreadable(f"raw-data index of {index} bytes")
            fh.read(index - used)
            obj.n_values, obj.has_data = n_values, True
        if index != _NO_DATA and path not in order:
            order.append(path)
        (n_props,) = struct.unpack(e + "I", fh.read(4))
        props = {}
        for _ in range(n_props):
            name = _string(fh, e)
            (dtype,) = struct.unpack(e + "I", fh.read(4))
            value = _value(fh, e, dtype, name in WAVEFORM)
            if name in WAVEFORM:
                props[name] = value
        out.append((path, props))
    return out


def _string(fh: BinaryIO, e: str) -> str:
    (n,) = struct.unpack(e + "I", fh.read(4))
    raw = fh.read(n)
    if len(raw) != n:
        raise _Unreadable("cut string")
    return raw.decode("utf-8", errors="replace")     # as npTDMS: a Latin-1 unit is no stop


def _value(fh: BinaryIO, e: str, dtype: int, wanted: bool) -> Any:
    """Return a property's value (None for one not ``wanted``: its bytes are skipped)."""
    if dtype == _STRING:
        return _string(fh, e)
    if dtype == _TIMESTAMP:
        raw = fh.read(16)
        if len(raw) != 16:
            raise _Unreadable("cut timestamp")
        if e == "<":
            fraction, seconds = struct.unpack("<Qq", raw)
        else:
            seconds, fraction = struct.unpack(">qQ", raw)
        return Stamp(seconds, fraction) if wanted else None
    if dtype in _FORMATS:
        raw = fh.read(_SIZES[dtype])
        return struct.unpack(e + _FORMATS[dtype], raw)[0] if wanted else None
    if dtype in _SIZES:       # complex values: not a waveform property, skipped
        fh.read(_SIZES[dtype])
        return None
    raise _Unreadable(f"property type {dtype:#x}")
