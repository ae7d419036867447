"""The free-decay window of a ring-down record: noise level, start and end, frequency."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smartrotor.errors import InputError


def noise_level(y: np.ndarray) -> float:
    """Estimate the standard deviation of white measurement noise in ``y`` [channel unit].

    The smaller of two estimates: the scatter of the last 10 % of the record about its mean, and
    the median absolute second difference (1.4826·MAD/√6), which ignores a slowly varying signal;
    at least 1e-10 of the record's peak (the round-off of a computed record).
    """
    y = np.asarray(y, dtype=float)
    tail = y[-max(8, y.size // 10):]
    d2 = np.diff(y, 2)
    est_d2 = 1.4826 * np.median(np.abs(d2 - np.median(d2))) / np.sqrt(6.0)
    # floor: a noise-free (computed) record has only round-off, which the fits must not chase
    floor = 1e-10 * float(np.max(np.abs(y))) if y.size else 0.0
    return float(max(min(np.std(tail), est_d2), floor, np.finfo(float).tiny))


def moving_max(x: np.ndarray, width: int) -> np.ndarray:
    """Return ``max(x[i:i + width])`` at every ``i`` (the last full window repeated at the end)."""
    width = max(1, min(int(width), x.size))
    view = np.lib.stride_tricks.sliding_window_view(x, width)
    out = np.empty_like(x)
    out[: view.shape[0]] = view.max(axis=1)
    out[view.shape[0]:] = out[view.shape[0] - 1]
    return out


@dataclass(frozen=True)
class DecayWindow:
    """Free-decay part of a record.

    Attributes
    ----------
    start : int
        First sample of the free decay.
    stop : int
        One past the last sample above the noise floor (envelope > 6 σ_noise).
    offset : float
        Steady value the decay tends to [channel unit].
    noise : float
        Noise standard deviation [channel unit].
    frequency_hz : float
        Coarse frequency of the decay [Hz].
    """

    start: int
    stop: int
    offset: float
    noise: float
    frequency_hz: float


def free_decay_window(
    y: np.ndarray, sample_rate_hz: float, drive: np.ndarray | None = None
) -> DecayWindow:
    """Find the free decay: after the drive is cut, until the envelope reaches the noise floor.

    With a drive channel the decay starts at the envelope maximum after the last drive sample
    above 20 % of its peak; without one, at the last time the envelope (moving maximum over a
    period) is at 90 % of its maximum.

    Raises
    ------
    InputError
        If no decay above the noise floor is found.
    """
    from smartrotor.signal.harmonics import dominant_frequency

    y = np.asarray(y, dtype=float)
    if y.size < 16 or not np.all(np.isfinite(y)):
        raise InputError("ring-down needs at least 16 finite samples")
    offset = float(np.median(y[-max(8, y.size // 10):]))
    noise = noise_level(y)
    cut = 0
    if drive is not None:
        d = np.abs(np.asarray(drive, dtype=float) - np.median(drive))
        if np.all(np.isfinite(d)) and d.max() > 0:
            on = np.flatnonzero(d > 0.2 * d.max())
            cut = int(on[-1]) + 1 if on.size else 0
    seg = y[cut:] - offset
    if seg.size < 16:
        raise InputError("the drive is never cut: no free decay in the record")
    # the frequency of the decay without a linear drift of the sensor (which would dominate
    # the lowest bins and read as "no oscillation")
    k = np.arange(seg.size, dtype=float)
    f0 = dominant_frequency(seg - np.polyval(np.polyfit(k, seg, 1), k), sample_rate_hz,
                            hann=False)
    if not (np.isfinite(f0) and f0 * seg.size / sample_rate_hz >= 2.0):
        # e.g. a rubbing joint that holds the response from the cut on
        raise InputError(f"no oscillation after the drive is cut (dominant frequency {f0:.3g} "
                         "Hz: fewer than two cycles in the record; a stuck joint?)")
    period = max(2, int(round(sample_rate_hz / f0)))
    env = moving_max(np.abs(seg), period)
    if drive is not None and cut > 0:
        start = cut + int(np.argmax(env[: max(1, 2 * period)]))
    else:
        start = cut + int(np.flatnonzero(env >= 0.9 * env.max())[-1])
    env_after = env[start - cut:]
    below = np.flatnonzero(env_after < 6.0 * noise)
    stop = start + (int(below[0]) + period if below.size else env_after.size)
    stop = min(stop, y.size)
    if stop - start < 2 * period:
        raise InputError("free decay shorter than two periods above the noise floor")
    return DecayWindow(start, stop, offset, noise, f0)


def zero_crossing_frequency(
    y: np.ndarray, sample_rate_hz: float, offset: float = 0.0, frequency_hz: float | None = None
) -> float:
    """Damped frequency [Hz] from the zero crossings of ``y − offset``.

    The zeros of ``A e^{−σt} cos(ω_d t + φ)`` are spaced exactly π/ω_d whatever the decay, so a
    line through crossing time against crossing number gives ω_d.  Crossings closer together
    than 0.3 of a half period of ``frequency_hz`` (noise near a zero) are merged into one;
    up- and down-crossings are fitted separately and averaged, which cancels to first order the
    shift an offset error gives.
    """
    x = np.asarray(y, dtype=float) - offset
    s = x < 0.0                 # not signbit: -0.0 beside +0.0 (a logger's "-0.000") is no
    idx = np.flatnonzero(s[1:] != s[:-1])          # crossing, and would give 0/0 below
    if idx.size < 3:
        raise InputError("fewer than three zero crossings in the decay")
    frac = x[idx] / (x[idx] - x[idx + 1])
    tc = (idx + frac) / sample_rate_hz
    if frequency_hz:
        gap = 0.3 * 0.5 / frequency_hz
        groups = np.concatenate([[0], np.cumsum(np.diff(tc) > gap)])
        tc = np.array([np.median(tc[groups == g]) for g in range(groups[-1] + 1)])
        ups = []
        for g in range(groups[-1] + 1):
            members = idx[groups == g]
            ups.append(bool(x[members[0]] < 0 and x[members[-1] + 1] >= 0))
        up = np.asarray(ups)
    else:
        up = ~s[idx + 1]
    freqs = []
    for sel in (up, ~up):
        if sel.sum() >= 2:
            times = tc[sel]
            k = np.arange(times.size)
            freqs.append(1.0 / np.polyfit(k, times, 1)[0])
    if not freqs:
        raise InputError("too few zero crossings in the decay")
    return float(np.mean(freqs))
