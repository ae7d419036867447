"""Quality checks of a raw record against its campaign and run sheet.

Each check returns :class:`Flag` objects.  A fatal flag stops the record (the pipeline raises
:class:`~smartrotor.errors.RecordError` naming the file, the channel and the problem); the others
are reported in the outputs' ``quality_flags`` column.  Flags in :data:`EXCLUDE_FROM_IDENTIFICATION`
keep the record's status ``ok`` but set ``usable_for_identification`` false, with the reason in
``exclusion_reason`` (the point stays in ``test_points.csv``).  Only mapped channels are checked;
the others are listed (``unmapped_channels``), never judged.  The same table is in
``data/raw/README.md``:

==========================  =====  =================================================================
code                        fatal  meaning
==========================  =====  =================================================================
missing_channel             yes*   a channel the test needs is not mapped or not in the file
                                   (*warning for an optional mapped channel)
empty_channel               yes    a mapped channel holds no samples
mixed_rates                 yes    mapped channels at different rates (unless ``resample: true``)
unsynchronised_channels     yes    mapped channels start at different times (by half a sample or
                                   more): not sampled together, their phases would be shifted
no_sample_rate              yes    a mapped channel states no sample rate (no TDMS
                                   ``wf_increment``, LVM ``Delta_X`` or time column), or
                                   contradictory ones
nonfinite                   yes*   NaN/Inf samples in a used channel (*warning if optional)
flat_channel                yes*   every sample of a used channel equal (dead or saturated
                                   sensor; *warning if optional)
length_mismatch             yes    mapped channels of one record differ in length
clipping                    no**   samples at the ADC rails (``adc_range``) or flat-topped
                                   (**excluded from identification; not the 1/rev pulse)
out_of_range                yes    samples beyond the ADC rails (``adc_range``) by more than 1 %
                                   of the range: no reading of that ADC (a corrupt file, or a
                                   wrong ``adc_range``)
glitch                      yes    samples more than 50 times the signal's half-range (over 99 %
                                   of its samples) from its median: a spike or corrupt samples
                                   (the analog channels of a steady response record; not the 1/rev
                                   pulse); in every channel, magnitudes above 1e30
sample_rate_mismatch        yes    the record's rate differs > 1 % from the run sheet's
                                   ``sample_rate_hz`` (else the campaign's)
time_irregular              yes    a time/X column step deviates > 5 % from the stated interval, or
                                   an LVM X column contradicts ``Delta_X`` (> 1 %), or a column
                                   has blanks between samples
time_unit_assumed           no     CSV time column without unit (seconds assumed) and no rate to
                                   check it against
calibration_not_monotonic   yes    a calibration polynomial (or zero gain) is not strictly
                                   monotonic over the ADC range (``adc_range``, else the samples)
implausible_flap_angle      yes    the calibrated flap angle beyond ±90° (a calibration off by a
                                   factor, or in the wrong unit)
implausible_load            yes    a calibrated thrust beyond 1e6 N or a flap moment or torque
                                   beyond 1e6 N m (a calibration or unit off by a factor)
too_few_revolutions         yes    fewer whole revolutions than ``min_revolutions`` (default 5)
pulse_missing               yes    rpm > 0 but no 1/rev pulse train found
pulse_irregular             yes*   1/rev periods deviate > 5 % (warning) or > 25 % (fatal)
rpm_mismatch                yes*   measured rpm vs run sheet: > 2 % warning, > 5 % fatal;
                                   fatal for a run sheet's rpm 0 when the 1/rev pulse shows
                                   ``min_revolutions`` regular revolutions
drive_frequency_mismatch    yes*   drive frequency vs ``excitation_hz``: > 1 % warning, > 5 % fatal
ringdown_not_single_mode    no**   a bench ring-down (rpm 0) whose zero crossings are more than
                                   5 % off the decay's spectral peak, or whose moving-block ζ
                                   differs from the matrix pencil's at the same frequency by more
                                   than 25 % (and 4 bootstrap σ; decay 30x the noise): a second
                                   mode, a tone (mains hum) or a drive not cut off (**excluded
                                   from identification)
voltage_mismatch            no**   drive amplitude vs ``voltage_rms`` (and ``ac_bias``) > 5 %
                                   (**excluded from identification); fatal beyond 50 %, and
                                   when the run sheet says 0 V and the drive carries over 1 V
truncated_last_line         no     a text record did not end with an end of line: its last row,
                                   cut, is dropped
truncated_file              no     a TDMS file whose last segment was cut (npTDMS reads the
                                   samples present; a shorter channel is ``length_mismatch``),
                                   an LVM file with fewer rows than its ``Samples`` declare
==========================  =====  =================================================================
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from smartrotor.records.record import ChannelInfo

#: thresholds of the checks (documented in docs/measurement.md)
PULSE_IRREGULAR_WARN = 0.05
PULSE_IRREGULAR_FATAL = 0.25
RPM_TOLERANCE = 0.02
RPM_FATAL = 0.05
DRIVE_FREQUENCY_TOLERANCE = 0.01
DRIVE_FREQUENCY_FATAL = 0.05
SAMPLE_RATE_TOLERANCE = 0.01
TIME_IRREGULARITY_FATAL = 0.05
VOLTAGE_TOLERANCE = 0.05
#: drive amplitude off the run sheet's by more than this fraction: fatal
VOLTAGE_FATAL = 0.5
#: drive fundamental [V] above which a run sheet's voltage_rms 0 is contradicted (fatal)
ZERO_DRIVE_V = 1.0
CLIP_FRACTION = 0.002
#: samples beyond the ADC rails by more than this fraction of the range are no reading
OUT_OF_RANGE_MARGIN = 0.01
#: samples this many half-ranges (0.5-99.5 percentile) from the median are a glitch
GLITCH_FACTOR = 50.0
#: calibrated flap angles beyond this [rad] (90 deg) are no trailing-edge flap deflection
MAX_FLAP_RAD = math.pi / 2
#: calibrated rotating-balance loads beyond these are no rotor test stand's [N, N m]: 1e6 N is
#: a hundred tonnes, over ten times the thrust of a full-scale heavy-lift rotor on a whirl tower
#: (a header unit 'MV', megavolt for mV, gave a thrust of 2e9 N as ok)
MAX_LOAD = {"thrust": 1.0e6, "flap_moment": 1.0e6, "torque": 1.0e6}
#: a sample of larger magnitude is no sensor reading in any unit (a corrupt file; squaring it
#: overflowed the analysis before)
ABSURD = 1e30
DEFAULT_MIN_REVOLUTIONS = 5

#: reader notes (``code: message``) that the outputs carry as warnings
NOTE_WARNINGS = frozenset({"truncated_last_line", "truncated_file"})

#: warning codes that keep a record out of the identification (status stays ok)
EXCLUDE_FROM_IDENTIFICATION = frozenset({"clipping", "voltage_mismatch",
                                         "ringdown_not_single_mode"})


@dataclass(frozen=True)
class Flag:
    """One quality finding: ``code``, the ``channel`` it concerns, a ``message``, ``fatal``."""

    code: str
    channel: str
    message: str
    fatal: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "fatal", bool(self.fatal))  # numpy booleans are not JSON

    def as_dict(self) -> dict[str, object]:
        """Plain mapping (for JSON)."""
        return asdict(self)


def check_channels(
    file_names: list[str], channel_map: Mapping[str, str], required: set[str],
    resolve: Mapping[str, str | None],
) -> list[Flag]:
    """Channels the test needs that are not mapped, and mapped channels absent from the file.

    ``resolve`` maps each channel-map key to the file channel it found (None if absent).
    Channels of the file that are not mapped are not judged (the pipeline lists them).
    """
    flags = []
    mapped = set(channel_map.values())
    for canonical in sorted(required - mapped):
        flags.append(Flag("missing_channel", canonical,
                          f"no channel of campaign.yaml 'channels' is mapped to {canonical!r}, "
                          "which this test needs", True))
    for key, canonical in channel_map.items():
        if resolve.get(key) is None:
            fatal = canonical in required
            several = [n for n in file_names if n.endswith(f"/{key}")]
            why = (f"is ambiguous: the record has {', '.join(several)}; map it as group/channel"
                   if len(several) > 1 else "not in the record")
            flags.append(Flag("missing_channel", key, f"channel {key!r} ({canonical}) {why}",
                              fatal))
    return flags


def check_nonfinite(data: Mapping[str, np.ndarray], required: set[str],
                    labels: Mapping[str, str]) -> list[Flag]:
    """Flag samples that are no measurement, per canonical channel (fatal if required).

    ``nonfinite``: NaN/Inf samples.  ``flat_channel``: every finite sample the same value (a
    disconnected, dead or fully saturated sensor; a flat flap channel gave a flap amplitude of
    1e-15 deg with an arbitrary phase and status ok).
    """
    flags = []
    for name, values in data.items():
        label = labels.get(name, name)
        v = np.asarray(values, dtype=float)
        bad = int(np.count_nonzero(~np.isfinite(v)))
        if bad:
            flags.append(Flag("nonfinite", label,
                              f"{bad} NaN/Inf samples in channel {label!r}", name in required))
        finite = v[np.isfinite(v)]
        if finite.size > 1 and np.all(finite == finite[0]):
            flags.append(Flag("flat_channel", label,
                              f"channel {label!r} is flat: all {finite.size} samples equal "
                              f"{finite[0]:.6g} (sensor disconnected, dead or saturated)",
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


def check_range(values: np.ndarray, channel: str, rails: tuple[float, float] | None = None,
                glitches: bool = True) -> list[Flag]:
    """Flag samples no ADC reading gives (beyond its rails) and gross glitches (both fatal).

    A corrupt file (a flipped bit, a wrong binary type, a spike written by other software) can
    hold samples of 1e6 or 1e100 in a channel of a few volts; one of them moves a harmonic's
    amplitude by orders of magnitude, and the record would pass every other check.  With
    ``rails`` (the campaign's ``adc_range``, in the channel's raw unit): samples beyond them by
    more than :data:`OUT_OF_RANGE_MARGIN` of the range.  Always: magnitudes beyond
    :data:`ABSURD` (no sensor reads 1e30 in any unit).  With ``glitches`` (a steady record's
    channels, whose percentiles describe the signal): samples farther than
    :data:`GLITCH_FACTOR` times the signal's half-range (its 0.5-99.5 percentiles) from its
    median — not for pulse trains, whose pulses may be rarer than 0.5 % of the samples, nor for
    a ring-down, whose signal may occupy less than that of a long quiet record.
    """
    v = np.asarray(values, dtype=float)
    finite = np.isfinite(v)
    if not finite.any():
        return []
    flags = []
    absurd = finite & (np.abs(v) > ABSURD)
    if absurd.any():
        first = int(np.flatnonzero(absurd)[0])
        return [Flag("glitch", channel,
                     f"channel {channel!r}: {int(absurd.sum())} samples of magnitude above "
                     f"{ABSURD:g} (first: sample {first}, {v[first]:.6g}): corrupt samples, no "
                     "sensor reading", True)]
    if rails is not None:
        lo, hi = min(rails), max(rails)
        margin = OUT_OF_RANGE_MARGIN * (hi - lo)
        beyond = finite & ((v > hi + margin) | (v < lo - margin))
        if beyond.any():
            first = int(np.flatnonzero(beyond)[0])
            flags.append(Flag("out_of_range", channel,
                              f"channel {channel!r}: {int(beyond.sum())} samples beyond the ADC "
                              f"range [{lo:g}, {hi:g}] (first: sample {first}, {v[first]:.6g}): "
                              "no reading of this ADC (a corrupt file, or a wrong adc_range)",
                              True))
    if glitches:
        good = v[finite]
        p_lo, median, p_hi = np.percentile(good, [0.5, 50.0, 99.5])
        half = 0.5 * (p_hi - p_lo)
        if half > 0:
            far = finite & (np.abs(v - median) > GLITCH_FACTOR * half)
            if far.any():
                first = int(np.flatnonzero(far)[0])
                flags.append(Flag("glitch", channel,
                                  f"channel {channel!r}: {int(far.sum())} samples more than "
                                  f"{GLITCH_FACTOR:g} times the signal's half-range from its "
                                  f"median (first: sample {first}, {v[first]:.6g}; 99 % of the "
                                  f"samples lie in [{p_lo:.6g}, {p_hi:.6g}]): a spike or "
                                  "corrupt samples", True))
    return flags


def check_flap_angle(flap_rad: np.ndarray, channel: str) -> list[Flag]:
    """Flag calibrated flap angles no trailing-edge flap reaches (beyond ±90°; fatal).

    The range check sees the raw volts; a calibration off by a factor (a gain of 7.6e6 for 7.6)
    gave a flap amplitude of 4.3e6° as ok.
    """
    v = np.asarray(flap_rad, dtype=float)
    v = v[np.isfinite(v)]
    if v.size and float(np.max(np.abs(v))) > MAX_FLAP_RAD:
        return [Flag("implausible_flap_angle", channel,
                     f"calibrated flap angle reaches {math.degrees(float(np.max(np.abs(v)))):.4g}"
                     f" deg in channel {channel!r}: beyond ±{math.degrees(MAX_FLAP_RAD):g} deg "
                     "no flap deflects (check the calibration and its unit)", True)]
    return []


def check_loads(loads: Mapping[str, np.ndarray], labels: Mapping[str, str]) -> list[Flag]:
    """Flag calibrated balance loads no rotor stand carries (beyond :data:`MAX_LOAD`; fatal).

    ``loads``: canonical channel -> calibrated samples [N or N m]; ``labels``: canonical ->
    the file's channel name.
    """
    flags = []
    for canonical, limit in MAX_LOAD.items():
        if canonical not in loads:
            continue
        v = np.asarray(loads[canonical], dtype=float)
        v = v[np.isfinite(v)]
        peak = float(np.max(np.abs(v))) if v.size else 0.0
        if peak > limit:
            unit = "N" if canonical == "thrust" else "N m"
            channel = labels.get(canonical, canonical)
            flags.append(Flag("implausible_load", channel,
                              f"calibrated {canonical} reaches {peak:.4g} {unit} in channel "
                              f"{channel!r}: beyond {limit:g} {unit} no rotor stand loads its "
                              "balance (check the calibration and the unit)", True))
    return flags


def check_sample_rate(rate: float, expected_hz: float | None, source: str) -> list[Flag]:
    """Check the record's rate against the expected one (run sheet, else campaign): > 1 % fatal.

    ``source`` names where the expectation comes from (for the message).
    """
    if not expected_hz or not math.isfinite(rate):
        return []
    if abs(rate - expected_hz) <= SAMPLE_RATE_TOLERANCE * expected_hz:
        return []
    ratio = rate / expected_hz
    hint = ""
    for factor in (1000.0, 60.0, 1e6):
        if abs(ratio / factor - 1) < 0.05 or abs(ratio * factor - 1) < 0.05:
            hint = f" (a factor {factor:g}: is the time column's unit right?)"
    return [Flag("sample_rate_mismatch", "*",
                 f"record sampled at {rate:.6g} Hz, {source} says {expected_hz:.6g} Hz{hint}",
                 True)]


def check_timing(infos: Mapping[str, ChannelInfo], expected_hz: float | None) -> list[Flag]:
    """Irregular or self-contradicting time bases, and time units taken for seconds."""
    flags = []
    for key, inf in infos.items():
        if inf.rate_conflict:
            flags.append(Flag("time_irregular", key, inf.rate_conflict, True))
        elif inf.time_irregularity > TIME_IRREGULARITY_FATAL:
            flags.append(Flag("time_irregular", key,
                              f"{inf.time_source or 'time base'} of channel {key!r} irregular: a "
                              f"step deviates {100 * inf.time_irregularity:.3g} % from the "
                              "interval", True))
    assumed = sorted({inf.time_source for inf in infos.values() if inf.time_unit_assumed})
    if assumed and not expected_hz:
        flags.append(Flag("time_unit_assumed", "time",
                          f"{assumed[0]} gives no unit: seconds assumed, and neither the run "
                          "sheet nor campaign.yaml gives a sample_rate_hz to check it"))
    return flags


def check_calibration(cal: Mapping[str, Any] | None, channel: str, lo: float,
                      hi: float) -> list[Flag]:
    """Flag a channel calibration not strictly monotonic over ``[lo, hi]`` (fatal)."""
    from smartrotor.records.calibration import monotonic_problem

    problem = monotonic_problem(cal, lo, hi)
    if problem:
        return [Flag("calibration_not_monotonic", channel,
                     f"calibration of channel {channel!r}: {problem}", True)]
    return []


def check_notes(notes: Sequence[str]) -> list[Flag]:
    """Reader notes that the outputs must carry (:data:`NOTE_WARNINGS`: a cut file)."""
    flags = []
    for note in notes:
        code, _, message = note.partition(": ")
        if code in NOTE_WARNINGS:
            flags.append(Flag(code, "*", message))
    return flags


def check_voltage(measured_amplitude: float, voltage_rms: float | None, ac_bias: float | None,
                  channel: str, canonical: str) -> list[Flag]:
    """Fundamental amplitude of the drive against the run sheet's ``voltage_rms`` (> 5 % warns).

    ``drive`` is the sine S of ``voltage_rms`` [V rms]: amplitude √2·V; ``drive_s1``/``drive_s2``
    are the ac-bias outputs S1/S2 whose fundamental is √2·V·(N + 1)/2 (paper Fig. 22; N =
    ``ac_bias``).
    """
    if voltage_rms is None or not math.isfinite(measured_amplitude):
        return []
    if voltage_rms <= 0:
        # no drive on the run sheet: a drive channel carrying volts says the sheet is wrong
        # (the point would be predicted, and fitted, at rest)
        if measured_amplitude > ZERO_DRIVE_V:
            return [Flag("voltage_mismatch", channel,
                         f"run sheet voltage_rms {voltage_rms:g} V, but the drive carries a "
                         f"fundamental of {measured_amplitude:.4g} V", True)]
        return []
    n = float(ac_bias or 1.0)
    expected = math.sqrt(2.0) * voltage_rms * ((n + 1.0) / 2.0 if canonical != "drive" else 1.0)
    dev = abs(measured_amplitude - expected) / expected
    if dev > VOLTAGE_TOLERANCE:
        # off by more than half: not the drive the run sheet says (1e-9 V against a 134 V
        # drive was predicted at 1e-9 V), so fatal; a few per cent: a warning
        return [Flag("voltage_mismatch", channel,
                     f"drive fundamental {measured_amplitude:.4g} V, run sheet voltage_rms "
                     f"{voltage_rms:g} V (ac_bias {n:g}) means {expected:.4g} V "
                     f"({100 * dev:.3g} % off)", dev > VOLTAGE_FATAL)]
    return []


def identification_use(status: str, flags: Sequence[Flag]) -> tuple[bool, str]:
    """``(usable_for_identification, exclusion_reason)`` of a processed record."""
    if status != "ok":
        return False, f"status {status}"
    reasons = [f"{f.code}: {f.message}" for f in flags if f.code in EXCLUDE_FROM_IDENTIFICATION]
    return (not reasons), "; ".join(reasons)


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
                              f"measured {rpm_measured:.5g} rpm, run sheet {rpm_nominal:g} rpm "
                              f"({100 * dev:.3g} % off)", dev > RPM_FATAL))
    return flags


#: largest relative difference of the moving-block ζ from the matrix pencil's on a bench
#: ring-down (bundled campaigns: <= 2.7 %; a second mode or a drive not cut off: 35-70 %)
ZETA_CROSS_CHECK_TOLERANCE = 0.25
#: largest relative difference of the zero-crossing frequency from the decay's spectral peak
#: (bundled campaigns: <= 1.5 %; a 2 % mains hum: 50 %)
FREQUENCY_CROSS_CHECK_TOLERANCE = 0.05
#: least ratio of the decay's first amplitude to the noise for the pencil to judge the moving
#: block (below, the pencil's own scatter, 33 % rms at 10, exceeds the tolerance)
CROSS_CHECK_MIN_SNR = 30.0


def check_ringdown_cross_check(zeta: float, zeta_check: float, zeta_std: float,
                               f_hz: float, f_check_hz: float, f_spectral_hz: float,
                               snr: float, channel: str) -> list[Flag]:
    """Moving-block ζ and frequency of a bench ring-down against independent estimates.

    The moving block and the matrix pencil both assume one viscously damped mode.  A tone
    (mains hum) or a second mode moves the zero crossings the moving block runs at away from
    the decay's spectral peak; a second mode or a forced remainder bends its envelope (ζ
    35-70 % off, bootstrap spread unchanged) while the pencil, which fits several
    exponentials, keeps the dominant mode.  The ζ comparison is made only where the pencil is
    a witness: the decay well above the noise (``snr``) and the pencil at the moving block's
    frequency (else it found another pole, which says nothing of the moving block).
    """
    def finite(*values: float) -> bool:
        return all(isinstance(v, float | int) and math.isfinite(v) for v in values)

    if finite(f_hz, f_spectral_hz) and f_spectral_hz > 0 \
            and abs(f_hz - f_spectral_hz) > FREQUENCY_CROSS_CHECK_TOLERANCE * f_spectral_hz:
        return [Flag("ringdown_not_single_mode", channel,
                     f"zero crossings at {f_hz:.5g} Hz, the decay's spectral peak at "
                     f"{f_spectral_hz:.5g} Hz: not one damped mode (a tone such as mains hum, "
                     "or a second mode?)")]
    if not finite(zeta, zeta_check, f_hz, f_check_hz, snr) or snr < CROSS_CHECK_MIN_SNR:
        return []
    if abs(f_check_hz - f_hz) > 0.02 * f_hz:
        return []
    std = zeta_std if finite(zeta_std) else 0.0
    if abs(zeta - zeta_check) > max(ZETA_CROSS_CHECK_TOLERANCE * abs(zeta_check), 4.0 * std):
        return [Flag("ringdown_not_single_mode", channel,
                     f"moving block ζ {zeta:.4g}, matrix pencil ζ {zeta_check:.4g} at the same "
                     f"{f_hz:.5g} Hz: not one damped mode (a second mode, or the drive not cut "
                     "off?)")]
    return []


def check_drive_frequency(measured_hz: float, nominal_hz: float | None, channel: str) -> list[Flag]:
    """Drive frequency against the run sheet's ``excitation_hz``."""
    if not nominal_hz:
        return []
    dev = abs(measured_hz - nominal_hz) / nominal_hz
    if dev > DRIVE_FREQUENCY_TOLERANCE:
        return [Flag("drive_frequency_mismatch", channel,
                     f"drive at {measured_hz:.5g} Hz, run sheet excitation_hz {nominal_hz:g} Hz "
                     f"({100 * dev:.3g} % off)", dev > DRIVE_FREQUENCY_FATAL)]
    return []
