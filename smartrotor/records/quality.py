"""Quality checks of a raw record against its campaign and run sheet.

Each check returns :class:`Flag` objects.  A fatal flag stops the record (the pipeline raises
:class:`~smartrotor.errors.RecordError` naming the file, the channel and the problem); the others
are reported in the outputs' ``quality_flags`` column.  Codes:

==========================  =====  =================================================================
code                        fatal  meaning
==========================  =====  =================================================================
missing_channel             yes*   a mapped channel the test needs is absent (*warning if optional)
extra_channel               no     a channel in the file is not in the campaign's channel map
nonfinite                   yes*   NaN or Inf samples in a used channel (*warning if optional)
length_mismatch             yes    channels of one record differ in length
clipping                    no     samples at the ADC rails (``adc_range``) or flat-topped
sample_rate_mismatch        yes*   channels disagree on the rate, or the time column is irregular;
                                   a rate differing from the campaign's ``sample_rate_hz`` warns
too_few_revolutions         yes    fewer whole revolutions than ``min_revolutions`` (default 5)
pulse_missing               yes    rpm > 0 but no 1/rev pulse train found
pulse_irregular             yes*   1/rev periods deviate > 5 % (warning) or > 25 % (fatal)
rpm_mismatch                no     measured rpm differs from the run sheet by > 2 %
drive_frequency_mismatch    no     drive frequency differs from ``excitation_hz`` by > 1 %
==========================  =====  =================================================================
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

#: thresholds of the checks (documented in docs/measurement.md)
PULSE_IRREGULAR_WARN = 0.05
PULSE_IRREGULAR_FATAL = 0.25
RPM_TOLERANCE = 0.02
DRIVE_FREQUENCY_TOLERANCE = 0.01
SAMPLE_RATE_TOLERANCE = 1e-3
TIME_IRREGULARITY_FATAL = 0.05
CLIP_FRACTION = 0.002
DEFAULT_MIN_REVOLUTIONS = 5


@dataclass(frozen=True)
class Flag:
    """One quality finding: ``code``, the ``channel`` it concerns, a ``message``, ``fatal``."""

    code: str
    channel: str
    message: str
    fatal: bool = False

    def as_dict(self) -> dict[str, object]:
        """Plain mapping (for JSON)."""
        return asdict(self)


def check_channels(
    file_names: list[str], channel_map: Mapping[str, str], required: set[str],
    resolve: Mapping[str, str | None],
) -> list[Flag]:
    """Missing (mapped but absent) and extra (present but unmapped) channels.

    ``resolve`` maps each channel-map key to the file channel it found (None if absent).
    """
    flags = []
    used = {v for v in resolve.values() if v}
    for key, canonical in channel_map.items():
        if resolve.get(key) is None:
            fatal = canonical in required
            flags.append(Flag("missing_channel", key,
                              f"channel {key!r} ({canonical}) not in the record", fatal))
    for name in file_names:
        if name not in used:
            flags.append(Flag("extra_channel", name,
                              f"channel {name!r} is not in the campaign channel map"))
    return flags


def check_nonfinite(data: Mapping[str, np.ndarray], required: set[str],
                    labels: Mapping[str, str]) -> list[Flag]:
    """NaN/Inf samples per canonical channel (fatal in required channels)."""
    flags = []
    for name, values in data.items():
        bad = int(np.count_nonzero(~np.isfinite(values)))
        if bad:
            flags.append(Flag("nonfinite", labels.get(name, name),
                              f"{bad} NaN/Inf samples in channel {labels.get(name, name)!r}",
                              name in required))
    return flags


def check_lengths(data: Mapping[str, np.ndarray]) -> list[Flag]:
    """Channels of unequal length (a truncated TDMS channel)."""
    lengths = {k: len(v) for k, v in data.items()}
    if len(set(lengths.values())) > 1:
        text = ", ".join(f"{k}: {n}" for k, n in lengths.items())
        return [Flag("length_mismatch", "*", f"channels differ in length ({text})", True)]
    return []


def check_clipping(values: np.ndarray, channel: str,
                   rails: tuple[float, float] | None = None) -> list[Flag]:
    """Flag samples at the ADC rails, or — without known rails — a flat top at the extreme.

    A channel is clipped if more than 0.2 % of its samples lie within 0.1 % of the range of a
    rail (with ``rails``) or exactly equal its maximum or minimum (without).
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return []
    limit = max(3, int(CLIP_FRACTION * v.size))
    if rails is not None:
        lo, hi = min(rails), max(rails)
        tol = 1e-3 * (hi - lo)
        n_hi = int(np.count_nonzero(v >= hi - tol))
        n_lo = int(np.count_nonzero(v <= lo + tol))
    else:
        n_hi = int(np.count_nonzero(v == v.max()))
        n_lo = int(np.count_nonzero(v == v.min()))
    if max(n_hi, n_lo) > limit and np.ptp(v) > 0:
        return [Flag("clipping", channel,
                     f"channel {channel!r} clipped: {max(n_hi, n_lo)} samples at the rail")]
    return []


def check_sample_rate(rates: Mapping[str, float], rate: float, time_irregularity: float,
                      expected_hz: float | None) -> list[Flag]:
    """Rates disagreeing between channels, irregular time column, or unlike the campaign's."""
    flags = []
    for name, r in rates.items():
        if abs(r - rate) > SAMPLE_RATE_TOLERANCE * rate:
            flags.append(Flag("sample_rate_mismatch", name,
                              f"channel {name!r} sampled at {r:.6g} Hz, record at {rate:.6g} Hz",
                              True))
    if time_irregularity > TIME_IRREGULARITY_FATAL:
        flags.append(Flag("sample_rate_mismatch", "time",
                          f"time column irregular: a step deviates {100 * time_irregularity:.3g}"
                          " % from the median", True))
    if expected_hz and abs(rate - expected_hz) > SAMPLE_RATE_TOLERANCE * expected_hz:
        flags.append(Flag("sample_rate_mismatch", "*",
                          f"record sampled at {rate:.6g} Hz, campaign expects "
                          f"{expected_hz:.6g} Hz"))
    return flags


def check_pulse(n_edges: int, irregularity: float, channel: str, n_revs: int,
                min_revs: int, rpm_nominal: float, rpm_measured: float | None) -> list[Flag]:
    """1/rev pulse present and regular, enough revolutions, speed as on the run sheet."""
    flags = []
    if n_edges < 2:
        return [Flag("pulse_missing", channel,
                     f"no 1/rev pulse train in channel {channel!r} (rpm {rpm_nominal:g} nominal)",
                     True)]
    if irregularity > PULSE_IRREGULAR_FATAL:
        flags.append(Flag("pulse_irregular", channel,
                          f"1/rev period deviates {100 * irregularity:.3g} % (missing or extra "
                          "pulses)", True))
    elif irregularity > PULSE_IRREGULAR_WARN:
        flags.append(Flag("pulse_irregular", channel,
                          f"1/rev period deviates {100 * irregularity:.3g} %"))
    if n_revs < min_revs:
        flags.append(Flag("too_few_revolutions", channel,
                          f"{n_revs} whole revolutions, at least {min_revs} needed", True))
    if rpm_measured is not None and rpm_nominal > 0:
        dev = abs(rpm_measured - rpm_nominal) / rpm_nominal
        if dev > RPM_TOLERANCE:
            flags.append(Flag("rpm_mismatch", channel,
                              f"measured {rpm_measured:.5g} rpm, run sheet {rpm_nominal:g} rpm"))
    return flags


def check_drive_frequency(measured_hz: float, nominal_hz: float | None, channel: str) -> list[Flag]:
    """Drive frequency against the run sheet's ``excitation_hz``."""
    if nominal_hz and abs(measured_hz - nominal_hz) > DRIVE_FREQUENCY_TOLERANCE * nominal_hz:
        return [Flag("drive_frequency_mismatch", channel,
                     f"drive at {measured_hz:.5g} Hz, run sheet {nominal_hz:g} Hz")]
    return []
