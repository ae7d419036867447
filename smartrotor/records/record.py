"""The one in-memory type of a raw test record, whatever file format it came from.

A file may hold channels at different rates (a TDMS file with decimated groups, an LVM file
with empty columns, a slow temperature beside a fast strain gauge): every channel keeps its own
rate and start (:class:`ChannelInfo`).  The record that is analysed is built from the channels
the campaign maps (:meth:`Record.select`); only there must the rates agree (or be resampled to a
common grid on request).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path

import numpy as np

from smartrotor.errors import RecordError
from smartrotor.fileio import sha256_of

#: relative tolerance within which two channel rates are "the same rate"
RATE_MATCH = 1e-6


@dataclass(frozen=True)
class ChannelInfo:
    """What a file says about one channel.

    Attributes
    ----------
    key : str
        Key of the channel in :attr:`Record.channels` (TDMS ``group/channel``).
    name : str
        Channel name without its group.
    group : str
        TDMS group ('' for the other formats).
    unit : str
        Unit as written in the file ('' when absent).
    rate_hz : float
        Sample rate [Hz] (NaN when the file states none for this channel).
    t0_s : float
        Time of the first sample [s] (TDMS ``wf_start_offset``, LVM ``X0``, CSV first time).
    n_samples : int
        Samples of the channel as declared by the file (LVM ``Samples``; else the array length).
    time_source : str
        Where the rate comes from (``wf_increment``, ``Delta_X``, ``time column 'time [ms]'``).
    time_irregularity : float
        Largest relative deviation of a sample interval from the stated one (time or X column;
        0 where the file states only an interval).
    rate_conflict : str
        Non-empty when the file contradicts itself about the rate (an LVM X column whose steps
        differ from ``Delta_X``): the message.
    time_unit_assumed : bool
        True when the time unit was not written and seconds were assumed (CSV ``time``).
    kind : str
        ``signal``, ``timestamp`` (absolute times as POSIX seconds [s]), ``empty`` (no samples)
        or ``text`` (not numeric: not in :attr:`Record.channels`).
    start_time : str
        Absolute time of the first sample where the file gives one (ISO 8601), else ''.
    unsupported : str
        Non-empty for a channel that is listed but cannot be read (not in
        :attr:`Record.channels`): why (complex samples, a scaling npTDMS cannot apply ...).
    """

    key: str
    name: str
    group: str = ""
    unit: str = ""
    rate_hz: float = math.nan
    t0_s: float = 0.0
    n_samples: int = 0
    time_source: str = ""
    time_irregularity: float = 0.0
    rate_conflict: str = ""
    time_unit_assumed: bool = False
    kind: str = "signal"
    start_time: str = ""
    unsupported: str = ""


def _common(values: Iterable[float], rel: float) -> float:
    vals = [v for v in values if math.isfinite(v)]
    if not vals:
        return math.nan
    ref = vals[0]
    if all(abs(v - ref) <= rel * max(abs(ref), 1e-300) for v in vals):
        return float(ref)
    return math.nan


@dataclass(frozen=True)
class Record:
    """A raw test record: channels in the units written in the file.

    Attributes
    ----------
    channels : dict[str, numpy.ndarray]
        Samples per channel, keyed by the name in the file (TDMS ``group/channel``).
    sample_rate_hz : float
        The rate all channels share [Hz]; NaN when they do not share one (see
        :attr:`channel_rates_hz` and :meth:`select`).
    units : dict[str, str]
        Unit string per channel as written in the file (``""`` when absent).
    source : str
        Path of the file the record was read from.
    sha256 : str
        SHA-256 of the file's bytes (provenance).
    format : str
        ``tdms``, ``lvm`` or ``csv``.
    t0_s : float
        Time of the first sample [s] shared by all channels (NaN when the starts differ).
    channel_rates_hz : dict[str, float]
        Sample rate of each channel as stated in the file [Hz] (NaN: none stated).
    time_irregularity : float
        Largest relative deviation of a sample interval from the stated one over the channels.
    info : dict[str, ChannelInfo]
        Everything the file says about each channel (also the ``text`` channels that hold no
        samples).
    notes : tuple of str
        What the reader noticed about the file as a whole, as ``code: message`` (e.g.
        ``truncated_last_line: ...``); the pipeline reports them as warnings.
    """

    channels: dict[str, np.ndarray]
    sample_rate_hz: float
    units: dict[str, str]
    source: str
    sha256: str
    format: str
    t0_s: float = 0.0
    channel_rates_hz: dict[str, float] = field(default_factory=dict)
    time_irregularity: float = 0.0
    info: dict[str, ChannelInfo] = field(default_factory=dict)
    notes: tuple[str, ...] = ()

    @classmethod
    def build(cls, path: str | Path, fmt: str, channels: Mapping[str, np.ndarray],
              info: Mapping[str, ChannelInfo], notes: Iterable[str] = (),
              sha256: str | None = None) -> Record:
        """Build a record read from ``path`` with its provenance (path, SHA-256).

        ``info`` describes every channel of ``channels`` (and may describe ``text`` channels
        that hold no samples).  The record's :attr:`sample_rate_hz` and :attr:`t0_s` are the
        common rate and start of the signal channels, NaN when they differ.
        """
        arrays = {k: np.asarray(v, dtype=float) for k, v in channels.items()}
        info = dict(info)
        for key in arrays:
            if key not in info:
                info[key] = ChannelInfo(key=key, name=key, n_samples=len(arrays[key]))
        sig = [info[k] for k in arrays if info[k].kind in ("signal", "timestamp")]
        rate = _common((i.rate_hz for i in sig), RATE_MATCH)
        if any(not math.isfinite(i.rate_hz) for i in sig):
            rate = math.nan
        starts = [i.t0_s for i in sig if math.isfinite(i.t0_s)]
        t0 = float(starts[0]) if starts else 0.0
        slack = 1e-9 + (0.5 / rate if math.isfinite(rate) else 0.0)
        if starts and max(starts) - min(starts) > slack:
            t0 = math.nan
        return cls(
            channels=arrays, sample_rate_hz=rate,
            units={k: info[k].unit for k in arrays}, source=str(path),
            sha256=sha256 if sha256 is not None else sha256_of(path), format=fmt,
            t0_s=t0,
            channel_rates_hz={k: info[k].rate_hz for k in arrays},
            time_irregularity=max((info[k].time_irregularity for k in arrays), default=0.0),
            info=info, notes=tuple(notes))

    @property
    def names(self) -> list[str]:
        """Channel names as in the file."""
        return list(self.channels)

    @property
    def n_samples(self) -> int:
        """Number of samples of the longest channel."""
        return max((len(v) for v in self.channels.values()), default=0)

    @property
    def duration_s(self) -> float:
        """Record length [s] (NaN when the channels do not share a rate)."""
        return self.n_samples / self.sample_rate_hz

    def time(self) -> np.ndarray:
        """Sample times [s] (of the common grid; NaN when the channels do not share a rate)."""
        return self.t0_s + np.arange(self.n_samples) / self.sample_rate_hz

    # -- look-up -------------------------------------------------------------------------
    def resolve(self, name: str) -> str:
        """Return the full channel key for ``name`` (exact, or a bare TDMS channel name if unique).

        Raises
        ------
        RecordError
            If no channel, or more than one TDMS group's channel, matches, or the channel holds
            text rather than samples.
        """
        if name in self.channels:
            return name
        if name in self.info:
            self._refuse(name)
        matches = [key for key, inf in self.info.items()
                   if inf.name == name and key in self.channels]
        if not matches:
            matches = [key for key in self.channels if key.rsplit("/", 1)[-1] == name]
        if len(matches) == 1:
            return matches[0]
        unread = [key for key, inf in self.info.items()
                  if inf.name == name and key not in self.channels]
        if not matches and len(unread) == 1:
            self._refuse(unread[0])
        if not matches:
            raise RecordError(
                f"{self.source}: channel {name!r} not found (channels: {', '.join(self.names)})"
            )
        raise RecordError(
            f"{self.source}: channel name {name!r} is ambiguous ({', '.join(matches)}); "
            "give it as group/channel"
        )

    def _refuse(self, key: str) -> None:
        """Raise the error of a channel that is listed but holds no readable samples."""
        inf = self.info[key]
        if inf.unsupported:
            raise RecordError(f"{self.source}: channel {key!r} cannot be read: {inf.unsupported}")
        raise RecordError(f"{self.source}: channel {key!r} holds text, not samples")

    def has(self, name: str) -> bool:
        """Tell whether :meth:`resolve` finds exactly one channel for ``name``."""
        try:
            self.resolve(name)
        except RecordError:
            return False
        return True

    def channel(self, name: str) -> np.ndarray:
        """Return the samples of channel ``name`` (see :meth:`resolve`)."""
        return self.channels[self.resolve(name)]

    def unit(self, name: str) -> str:
        """Return the unit string of channel ``name`` as written in the file."""
        return self.units.get(self.resolve(name), "")

    def rate(self, name: str) -> float:
        """Sample rate of channel ``name`` [Hz] (NaN: the file states none)."""
        return self.channel_rates_hz.get(self.resolve(name), math.nan)

    def start(self, name: str) -> float:
        """Time of the first sample of channel ``name`` [s]."""
        key = self.resolve(name)
        return self.info[key].t0_s if key in self.info else self.t0_s

    # -- the record that is analysed ----------------------------------------------------
    def select(self, names: Iterable[str], resample: bool = False) -> Record:
        """Return the record of the channels ``names`` alone, on one time grid.

        Each name is resolved (:meth:`resolve`).  A channel shorter than the file's columns
        (an LVM column with fewer ``Samples`` than rows, padded by blanks) is cut to its
        declared length.  The channels must share a rate; with ``resample`` a channel at a
        rate in a ratio of small integers to the highest one is resampled to it (polyphase
        filter, :func:`scipy.signal.resample_poly`) when the starts agree.

        Raises
        ------
        RecordError
            Naming the channels and their rates, if a channel states no rate, is empty, or the
            rates differ (and cannot be resampled); naming the file always.
        """
        keys = list(dict.fromkeys(self.resolve(n) for n in names))
        infos = {k: self.info.get(k, ChannelInfo(key=k, name=k, rate_hz=self.sample_rate_hz,
                                                  t0_s=self.t0_s, n_samples=len(self.channels[k])))
                 for k in keys}
        for k, inf in infos.items():
            if inf.kind == "empty" or len(self.channels[k]) == 0:
                raise RecordError(f"{self.source}: channel {k!r} is empty (no samples)",
                                  code="empty_channel")
            if not (math.isfinite(inf.rate_hz) and inf.rate_hz > 0):
                why = f": {inf.rate_conflict}" if inf.rate_conflict else ""
                raise RecordError(f"{self.source}: channel {k!r} states no sample rate "
                                  f"(TDMS wf_increment, LVM Delta_X or a time column){why}",
                                  code="no_sample_rate")
        channels = {k: _declared(self.channels[k], infos[k].n_samples) for k in keys}
        rates = {k: infos[k].rate_hz for k in keys}
        top = max(rates.values()) if rates else math.nan
        _same_start(self.source, infos, top)
        differ = {k: r for k, r in rates.items() if abs(r - top) > RATE_MATCH * top}
        if differ:
            listing = ", ".join(f"{k!r} {r:.6g} Hz" for k, r in rates.items())
            if not resample:
                raise RecordError(
                    f"{self.source}: the mapped channels are sampled at different rates "
                    f"({listing}); map channels of one rate, or set 'resample: true' in "
                    "campaign.yaml to resample them to the highest rate")
            t_top = next(infos[k].t0_s for k in keys if k not in differ)
            for k, r in differ.items():
                ratio = Fraction(top / r).limit_denominator(64)
                if abs(float(ratio) - top / r) > 1e-9 * top / r:
                    raise RecordError(
                        f"{self.source}: cannot resample channel {k!r} from {r:.6g} Hz to "
                        f"{top:.6g} Hz (not a ratio of small integers; channels: {listing})")
                if abs(infos[k].t0_s - t_top) > 0.5 / top:
                    raise RecordError(
                        f"{self.source}: cannot resample channel {k!r}: it starts at "
                        f"{infos[k].t0_s:.6g} s, the other channels at {t_top:.6g} s",
                        code="unsynchronised_channels")
                channels[k] = _resample(channels[k], ratio)
                infos[k] = replace(infos[k], rate_hz=top, n_samples=len(channels[k]),
                                   time_source=f"{infos[k].time_source}, resampled from "
                                               f"{r:.6g} Hz")
        infos = {k: replace(i, n_samples=len(channels[k])) for k, i in infos.items()}
        return Record.build(self.source, self.format, channels, infos, notes=self.notes,
                            sha256=self.sha256)


def _same_start(source: str, infos: Mapping[str, ChannelInfo], rate: float) -> None:
    """Refuse channels whose first-sample times differ by half a sample or more.

    TDMS channels of different DAQ tasks carry their own ``wf_start_time`` (and
    ``wf_start_offset``); taken as one record they would be shifted against each other (phases
    wrong by the offset).  Absolute starts are compared where every channel has one.
    """
    absolute, relative = {}, {}
    for k, inf in infos.items():
        if inf.kind == "timestamp" or not math.isfinite(inf.t0_s):
            continue
        relative[k] = inf.t0_s
        try:
            stamp = np.datetime64(inf.start_time or "NaT", "ns")
        except (TypeError, ValueError):
            continue
        if not np.isnat(stamp):
            absolute[k] = (stamp - np.datetime64(0, "ns")).astype(np.int64) / 1e9 + inf.t0_s
    # absolute starts where every channel has one, else the starts relative to the file's
    starts = absolute if len(absolute) == len(relative) else relative
    if len(starts) < 2 or not math.isfinite(rate):
        return
    first, last = min(starts.values()), max(starts.values())
    if last - first >= 0.5 / rate:
        listing = ", ".join(f"{k!r} {infos[k].start_time or 'start'} + {infos[k].t0_s:.6g} s"
                            for k in starts)
        raise RecordError(
            f"{source}: the mapped channels start at different times ({listing}; "
            f"{last - first:.6g} s apart, more than half a sample): they were not sampled "
            "together (map channels of one acquisition)", code="unsynchronised_channels")


def _declared(values: np.ndarray, n_declared: int) -> np.ndarray:
    """Cut a column to its declared length when only blanks (NaN) follow it."""
    v = np.asarray(values, dtype=float)
    if 0 < n_declared < v.size and not np.any(np.isfinite(v[n_declared:])):
        return v[:n_declared]
    return v


def _resample(values: np.ndarray, ratio: Fraction) -> np.ndarray:
    from scipy.signal import resample_poly

    v = np.asarray(values, dtype=float)
    n_out = int(round(v.size * ratio.numerator / ratio.denominator))
    out = resample_poly(v, ratio.numerator, ratio.denominator)
    return np.asarray(out[:n_out], dtype=float)
