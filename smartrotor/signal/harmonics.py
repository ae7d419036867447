"""Rotor speed, azimuth and harmonic content of rotor test records.

Conventions (see ``docs/measurement.md``):

- Azimuth ψ = 0 at each rising edge of the 1/rev pulse, increasing linearly in time between
  consecutive edges (edge times first smoothed, see :func:`smooth_edges`).
- n/rev harmonics: ``y(ψ) = y0 + Σ A_n cos(nψ + φ_n)``. The amplitude ``A_n`` is half the
  peak-to-peak of that harmonic; the phase ``φ_n`` is relative to the 1/rev pulse.
- Tones (a frequency that need not be a whole harmonic, e.g. 10 Hz at 2000 rpm, or at 0 rpm):
  ``y(t) = A cos(2π f (t − t_start) + φ)`` with ``t_start`` the first sample; the phase of the flap
  relative to the drive is ``φ_flap − φ_drive`` wrapped to (−180°, 180°] (negative = flap lags).

All functions are pure: numpy arrays in, numbers out; nothing here knows about files.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smartrotor.errors import InputError

#: default number of consecutive 1/rev edges over which a local quadratic smooths trigger jitter
SMOOTH_REVS = 31


def _pulse_levels(y: np.ndarray, min_contrast: float) -> tuple[float, float, bool] | None:
    """Idle and pulse levels of a pulse train, and whether it is active-low (None: no train).

    The 2nd and 99.8th percentiles (robust to a spike; a pulse is the shorter state, so a
    train high more than half the time is inverted) for pulses of 2 % of a revolution and more.
    A narrower pulse leaves both percentiles on the idle level: then the idle level is the
    median, the pulse samples those more than 8 robust σ from it on the side that has more of
    them (an active-low open-collector sensor's are below), and the pulse level their median.
    """
    def noise_of(values: np.ndarray) -> float:
        return float(1.4826 * np.median(np.abs(values - np.median(values)))) if values.size \
            else 0.0

    lo, hi = (float(v) for v in np.percentile(y, [2.0, 99.8]))
    inverted = bool(np.mean(y > 0.5 * (lo + hi)) > 0.5)
    if inverted:
        lo, hi = -hi, -lo
    span = hi - lo
    yy = -y if inverted else y
    # two levels, not the spread of one: few samples between them (the edges only; a noise
    # band between its own percentiles holds most of them)
    between = float(np.mean((yy > lo + 0.3 * span) & (yy < lo + 0.7 * span))) if span > 0 \
        else 1.0
    if span > 0 and span >= min_contrast * noise_of(yy[yy < lo + 0.5 * span]) \
            and between < 0.05:
        return lo, hi, inverted
    med = float(np.median(y))
    sigma = noise_of(y)
    threshold = max(8.0 * sigma, 1e-12 * float(np.max(np.abs(y))))
    up, down = y > med + threshold, y < med - threshold
    inverted = int(down.sum()) > int(up.sum())
    beyond = (-y[down] if inverted else y[up])
    if beyond.size < 2:
        return None
    lo = -med if inverted else med
    hi = float(np.median(beyond))
    span = hi - lo
    if span <= 0 or span < min_contrast * sigma:
        return None
    return lo, hi, inverted


def pulse_edges(
    pulse: np.ndarray, sample_rate_hz: float, t0_s: float = 0.0, min_contrast: float = 8.0
) -> np.ndarray:
    """Find the times of the rising edges of a 1/rev pulse train [s].

    The two levels are the 2nd and 99.8th percentiles (a pulse is the shorter state: active-high
    if high less than half the time, otherwise the signal is inverted first); for a pulse
    narrower than 2 % of a revolution, active-high or active-low (an open-collector sensor),
    the median and the median of the samples far from it (:func:`_pulse_levels`).  Edges are
    found with hysteresis
    (40 % / 60 % of the level difference) and located to a fraction of a sample by linear
    interpolation of the 50 % crossing.

    Parameters
    ----------
    pulse : numpy.ndarray
        Pulse channel samples [any unit].
    sample_rate_hz : float
        Sample rate [Hz].
    t0_s : float
        Time of the first sample [s].
    min_contrast : float
        Required ratio of the level difference to the noise of the low level.

    Returns
    -------
    numpy.ndarray
        Rising-edge times [s]; empty if the channel holds no pulse train.
    """
    y = np.asarray(pulse, dtype=float)
    if y.size < 4 or not np.all(np.isfinite(y)):
        return np.empty(0)
    levels = _pulse_levels(y, min_contrast)
    if levels is None:
        return np.empty(0)
    lo, hi, inverted = levels
    if inverted:
        y = -y
    span = hi - lo
    mid = lo + 0.5 * span
    state = np.full(y.size, np.nan)
    state[y > lo + 0.6 * span] = 1.0
    state[y < lo + 0.4 * span] = 0.0
    idx = np.where(np.isfinite(state), np.arange(y.size), 0)
    np.maximum.accumulate(idx, out=idx)
    filled = state[idx]
    filled[~np.isfinite(filled)] = filled[np.isfinite(filled)][0] if np.any(
        np.isfinite(filled)) else 0.0
    rising = np.flatnonzero((filled[1:] == 1.0) & (filled[:-1] == 0.0)) + 1
    times = []
    for i in rising:
        j = i
        while j > 0 and y[j - 1] >= mid:  # walk back to the 50 % crossing
            j -= 1
        if j == 0:
            continue
        frac = (mid - y[j - 1]) / (y[j] - y[j - 1])
        times.append(j - 1 + frac)
    return t0_s + np.asarray(times, dtype=float) / sample_rate_hz


def _local_quadratic(e: np.ndarray, w: int) -> np.ndarray:
    k = np.arange(w) - w // 2
    pinv = np.linalg.pinv(np.vander(k, 3, increasing=True))  # 3 x w: local quadratic
    coef = np.lib.stride_tricks.sliding_window_view(e, w) @ pinv.T  # (n-w+1, 3)
    half = w // 2
    head = np.vander(np.arange(-half, 0), 3, increasing=True) @ coef[0]
    tail = np.vander(np.arange(1, half + 1), 3, increasing=True) @ coef[-1]
    return np.concatenate([head, coef[:, 0], tail])


def smooth_edges(edges: np.ndarray, window: int = SMOOTH_REVS) -> np.ndarray:
    """Smooth 1/rev edge times against trigger jitter, keeping the rotor's speed changes.

    Trigger jitter is uncorrelated from one revolution to the next while the rotor speed, held
    by the rotor's inertia, changes slowly.  Two smoothers of edge time against revolution index
    are compared: a global polynomial of degree 1–3 (degree by the Bayesian information
    criterion) and a local quadratic over ``window`` edges (Savitzky–Golay).  The global fit,
    which removes the most jitter, is used unless its residual exceeds the local one's by 25 %
    (a speed variation no low-order polynomial follows).

    Parameters
    ----------
    edges : numpy.ndarray
        Edge times [s].
    window : int
        Edges in the local fit (odd; reduced to the number of edges); < 5 disables smoothing.
    """
    e = np.asarray(edges, dtype=float)
    return _smooth(e, window)[0]


def _smooth(e: np.ndarray, window: int) -> tuple[np.ndarray, int]:
    """Smoothed edges and the global polynomial degree used (0: local quadratic or none)."""
    w = min(int(window), e.size)
    if w % 2 == 0:
        w -= 1
    if w < 5:
        return e.copy(), 0
    n = e.size
    x = (np.arange(n) - (n - 1) / 2.0) / max(n - 1, 1)
    best, best_bic, best_rms, best_deg = e, np.inf, np.inf, 0
    for deg in range(1, min(3, n - 3) + 1):
        fit = np.polyval(np.polyfit(x, e, deg), x)
        rss = float(np.sum((e - fit) ** 2))
        bic = n * np.log(max(rss / n, 1e-300)) + (deg + 1) * np.log(n)
        if bic < best_bic:
            best, best_bic, best_rms, best_deg = fit, bic, np.sqrt(rss / n), deg
    local = _local_quadratic(e, w)
    local_rms = float(np.sqrt(np.mean((e - local) ** 2)))
    if best_rms <= 1.25 * local_rms + 1e-15:
        return best, best_deg
    return local, 0


def rotor_speed_rpm(edges: np.ndarray) -> float:
    """Mean rotor speed [rpm] from 1/rev edge times: least-squares slope of time against index."""
    e = np.asarray(edges, dtype=float)
    if e.size < 2:
        raise InputError("rotor speed needs at least two 1/rev pulses")
    k = np.arange(e.size) - (e.size - 1) / 2.0
    period = float(np.sum(k * (e - e.mean())) / np.sum(k * k))
    return 60.0 / period


def pulse_irregularity(edges: np.ndarray) -> float:
    """Largest relative deviation of a 1/rev period from the median period (0 = regular)."""
    periods = np.diff(np.asarray(edges, dtype=float))
    if periods.size == 0:
        return float("inf")
    med = np.median(periods)
    return float(np.max(np.abs(periods - med)) / med)


def azimuth(t: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Rotor azimuth [rad] at times ``t``: 2π·(k + fraction of revolution k); NaN outside edges."""
    e = np.asarray(edges, dtype=float)
    psi = np.interp(t, e, 2.0 * np.pi * np.arange(e.size), left=np.nan, right=np.nan)
    return psi


@dataclass(frozen=True)
class NRevHarmonics:
    """n/rev content of a channel over whole revolutions.

    Attributes
    ----------
    rpm : float
        Mean rotor speed [rpm].
    n : numpy.ndarray
        Harmonic numbers 1…n_max.
    amplitude : numpy.ndarray
        ``A_n`` [channel unit] (half peak-to-peak).
    phase_deg : numpy.ndarray
        ``φ_n`` relative to the 1/rev pulse [deg], in (−180, 180].
    mean : float
        Mean over the revolutions analysed [channel unit].
    n_revolutions : int
        Whole revolutions analysed.
    """

    rpm: float
    n: np.ndarray
    amplitude: np.ndarray
    phase_deg: np.ndarray
    mean: float
    n_revolutions: int


def _trapezoid(values: np.ndarray, x: np.ndarray) -> complex:
    return complex(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(x)))


def nrev_harmonics(
    y: np.ndarray,
    sample_rate_hz: float,
    edges: np.ndarray,
    n_max: int = 10,
    t0_s: float = 0.0,
    smooth: int = SMOOTH_REVS,
    refine_speed: bool = True,
) -> NRevHarmonics:
    """Amplitudes and phases of the n/rev harmonics over the whole revolutions of a record.

    ``c_n = 1/(2πK) ∫ y e^{−inψ} dψ`` over the K whole revolutions between the first and last
    1/rev edge, by the trapezoidal rule on the original samples in the azimuth variable (the
    end samples interpolated onto the edges).  This is synchronous averaging without resampling,
    so no interpolation filter attenuates the higher harmonics, and no leakage arises from a
    record that is not a whole number of revolutions.  ``A_n = 2|c_n|``, ``φ_n = arg c_n``.

    Parameters
    ----------
    y : numpy.ndarray
        Channel samples [any unit].
    sample_rate_hz : float
        Sample rate [Hz].
    edges : numpy.ndarray
        1/rev rising-edge times [s] (from :func:`pulse_edges`).
    n_max : int
        Highest harmonic.
    t0_s : float
        Time of the first sample [s].
    smooth : int
        Window of :func:`smooth_edges` (< 5 uses the raw edges).
    refine_speed : bool
        When the edges fit a constant speed, refine that speed within ±3 standard errors of the
        pulse estimate by maximising the n/rev power of ``y`` (the pulse alone leaves an
        azimuth drift of ~2πn·σ_jitter·√(12/K) rad over K revolutions, a few % at 10/rev for
        0.5 % jitter on 20 revolutions).  The phase reference stays the mean pulse azimuth.

    Raises
    ------
    InputError
        With fewer than two edges inside the record, or a non-finite sample in the analysed span.
    """
    y = np.asarray(y, dtype=float)
    e_raw = np.asarray(edges, dtype=float)
    if e_raw.size < 2:
        raise InputError("n/rev harmonics need at least two 1/rev pulses (one revolution)")
    if n_max < 1:
        raise InputError(f"n_max must be >= 1, got {n_max}")
    e, degree = _smooth(e_raw, smooth)
    t = t0_s + np.arange(y.size) / sample_rate_hz
    inside = (t > e[0]) & (t < e[-1])
    if not np.any(inside):
        raise InputError("the 1/rev edges lie outside the record")
    ts = np.concatenate([[e[0]], t[inside], [e[-1]]])
    ys = np.concatenate([[np.interp(e[0], t, y)], y[inside], [np.interp(e[-1], t, y)]])
    if not np.all(np.isfinite(ys)):
        raise InputError("non-finite samples in the revolutions analysed")
    psi = azimuth(ts, e)
    psi[0], psi[-1] = 0.0, 2.0 * np.pi * (e.size - 1)
    n = np.arange(1, n_max + 1)
    if degree == 1 and refine_speed and e.size >= 5:
        psi = _refine_constant_speed(ys, psi, e_raw, n)
    total = psi[-1] - psi[0]
    coeffs = np.array([_trapezoid(ys * np.exp(-1j * k * psi), psi) for k in n]) / total
    mean = _trapezoid(ys, psi).real / total
    return NRevHarmonics(
        rpm=rotor_speed_rpm(e_raw),
        n=n,
        amplitude=2.0 * np.abs(coeffs),
        phase_deg=np.degrees(np.angle(coeffs)),
        mean=mean,
        n_revolutions=int(e.size - 1),
    )


def _refine_constant_speed(ys: np.ndarray, psi: np.ndarray, e_raw: np.ndarray,
                           n: np.ndarray) -> np.ndarray:
    """Rescale the azimuth about the edges' centroid to maximise the n/rev power of ``ys``."""
    k = np.arange(e_raw.size)
    slope, _ = np.polyfit(k, e_raw, 1)
    resid = e_raw - np.polyval(np.polyfit(k, e_raw, 1), k)
    se = np.sqrt(np.sum(resid**2) / max(k.size - 2, 1) / np.sum((k - k.mean()) ** 2))
    rel = 3.0 * se / slope
    if not np.isfinite(rel) or rel <= 0:
        return psi
    centre = 0.5 * (psi[0] + psi[-1])
    sub = slice(None, None, max(1, psi.size // 20000))
    yy, pp = ys[sub], psi[sub] - centre

    def neg_power(scale: float) -> float:
        ph = pp * scale
        return -float(sum(abs(np.sum(yy * np.exp(-1j * m * ph))) ** 2 for m in n))

    scale = _golden(neg_power, 1.0 - rel, 1.0 + rel, tol=1e-9, max_iter=40)
    return centre + (psi - centre) * scale


def dominant_frequency(
    y: np.ndarray,
    sample_rate_hz: float,
    f_min_hz: float = 0.0,
    f_max_hz: float | None = None,
    hann: bool = True,
) -> float:
    """Frequency of the strongest spectral line [Hz], refined to a fraction of a bin.

    Hann-windowed FFT peak in ``[f_min_hz, f_max_hz]``, then golden-section maximisation, within
    ±1 bin, of the variance explained by a least-squares sinusoid (exact for one tone in noise,
    free of the bias the negative-frequency image gives a periodogram peak).  ``hann=False``
    uses no window (for a transient at the start of a record, which a Hann window would hide).
    """
    y = np.asarray(y, dtype=float)
    y = y - y.mean()
    n = y.size
    if n < 8:
        raise InputError("too few samples to estimate a frequency")
    nfft = 1 << int(np.ceil(np.log2(4 * n)))
    spec = np.abs(np.fft.rfft(y * np.hanning(n) if hann else y, nfft))
    freqs = np.fft.rfftfreq(nfft, 1.0 / sample_rate_hz)
    band = (freqs >= max(f_min_hz, 0.5 * sample_rate_hz / n)) & (
        freqs <= (f_max_hz if f_max_hz is not None else 0.5 * sample_rate_hz)
    )
    if not np.any(band):
        raise InputError("empty frequency band")
    f0 = float(freqs[band][np.argmax(spec[band])])
    t = np.arange(n) / sample_rate_hz

    def power(f: float) -> float:  # minus the variance explained by a sinusoid at f
        w = 2 * np.pi * f * t
        basis = np.column_stack([np.cos(w), np.sin(w), np.ones_like(t)])
        coef, *_ = np.linalg.lstsq(basis, y, rcond=None)
        return -float(np.dot(basis @ coef, y))

    # within one bin of the peak and never outside the band searched (a drift dominating the
    # lowest bins took the search below 0 Hz)
    lo_f = max(f0 - sample_rate_hz / n, float(freqs[band][0]))
    hi_f = min(f0 + sample_rate_hz / n, float(freqs[band][-1]))
    return _golden(power, lo_f, hi_f) if hi_f > lo_f else f0


def _golden(fun, a: float, b: float, tol: float = 1e-10, max_iter: int = 80) -> float:  # noqa: ANN001
    """Minimise a unimodal scalar function on [a, b] by golden-section search."""
    g = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = fun(c), fun(d)
    for _ in range(max_iter):
        if abs(b - a) < tol * max(1.0, abs(a)):
            break
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = fun(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = fun(d)
    return 0.5 * (a + b)


@dataclass(frozen=True)
class Tone:
    """Amplitude and phase of one frequency in a record.

    Attributes
    ----------
    frequency_hz : float
        Frequency analysed [Hz].
    amplitude : float
        ``A`` [channel unit] (half peak-to-peak).
    phase_deg : float
        ``φ`` of ``A cos(2πf(t − t_start) + φ)`` [deg].
    mean : float
        Steady value [channel unit].
    """

    frequency_hz: float
    amplitude: float
    phase_deg: float
    mean: float


def tone_basis(t: np.ndarray, finite: np.ndarray, sample_rate_hz: float, t0_s: float,
               frequency_hz: float, edges: np.ndarray | None, n_rev: int,
               n_overtones: int) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """Fit window, design matrix and fitted line frequencies of the tone fit (:func:`tone`).

    Parameters
    ----------
    t : ndarray
        Sample times [s].
    finite : ndarray of bool
        Samples that may be used (finite values).
    sample_rate_hz : float
        Sample rate [Hz].
    t0_s : float
        Time origin of the phases [s].
    frequency_hz : float
        The tone [Hz].
    edges : ndarray or None
        1/rev edge times [s]; with them the n/rev harmonics join the model.
    n_rev : int
        Highest rotor harmonic in the model.
    n_overtones : int
        Overtones ``k f`` of the tone in the model (k <= n_overtones).

    Returns
    -------
    keep : ndarray of bool
        Samples in the fit (whole excitation periods, within the edges).
    basis : ndarray
        Columns: constant, cos/sin of each tone component, cos/sin of each n/rev kept.
    lines : list of float
        Frequencies of the fitted lines as sampled, in [0, fs/2] [Hz] (tone components, then
        the n/rev kept).  A component that would alias onto another line, 0 Hz or fs/2
        (within 0.01 of a resolution bin: collinear) is left out, and an n/rev within a bin
        of a tone component.

    Raises
    ------
    InputError
        If fewer than four samples, or less than one period, are left, or the tone is at or
        beyond the Nyquist frequency (or aliases onto 0 Hz).
    """
    keep = finite.copy()
    psi = None
    if edges is not None and len(edges) >= 2:
        e = smooth_edges(np.asarray(edges, dtype=float))
        keep &= (t >= e[0]) & (t <= e[-1])
        psi = azimuth(t, e)
    t_k = t[keep]
    if t_k.size < 4:
        raise InputError("too few valid samples for a tone fit")
    periods = np.floor((t_k[-1] - t_k[0]) * frequency_hz)
    if periods < 1:
        raise InputError(f"record shorter than one period of {frequency_hz} Hz")
    keep &= t <= t_k[0] + periods / frequency_hz + 0.5 / sample_rate_hz
    tt = t[keep] - t0_s
    resolution = 1.0 / max(tt[-1] - tt[0], 1e-300)
    nyquist = 0.5 * sample_rate_hz

    def alias(f: float) -> float:
        """Return the frequency a sampled line of ``f`` shows, in [0, fs/2]."""
        return abs((f + nyquist) % sample_rate_hz - nyquist)

    if alias(frequency_hz) < 0.01 * resolution or nyquist - alias(frequency_hz) < 0.01 * \
            resolution or frequency_hz > nyquist:
        raise InputError(f"the tone at {frequency_hz:.6g} Hz is not measurable at "
                         f"{sample_rate_hz:.6g} samples/s (at or beyond the Nyquist frequency "
                         f"{nyquist:.6g} Hz, or aliased onto 0 Hz)")
    # lines already in the model, as sampled: the constant (0 Hz) and the Nyquist frequency,
    # where a sine column vanishes; a component aliasing onto one of them (an overtone 3f at
    # fs/4 onto f, 2f at fs/3 onto f, 3f at fs/3 onto 0 Hz) would split its line with it.
    # Only the (nearly) collinear are left out: lines a fraction of a bin apart are still told
    # apart by the least-squares fit (2f of 333.36 Hz at 1 kHz, 0.3 bin from f: dropping it
    # biased the tone by 23 %)
    taken = [0.0, nyquist]

    def free(f: float) -> bool:
        return min(abs(alias(f) - g) for g in taken) >= 0.01 * resolution

    cols = [np.ones_like(tt)]
    tone_freqs = []
    for k in range(1, n_overtones + 1):
        f = k * frequency_hz
        if k > 1 and not free(f):
            continue
        tone_freqs.append(f)
        taken.append(alias(f))
        cols += [np.cos(2 * np.pi * f * tt), np.sin(2 * np.pi * f * tt)]
    lines = [alias(f) for f in tone_freqs]
    if psi is not None:
        rotor_hz = rotor_speed_rpm(edges) / 60.0
        p = psi[keep]
        for n in range(1, n_rev + 1):
            # an n/rev within a bin of a tone component: the tone stands for it
            if min(abs(n * rotor_hz - f) for f in tone_freqs) < resolution \
                    or not free(n * rotor_hz):
                continue
            taken.append(alias(n * rotor_hz))
            cols += [np.cos(n * p), np.sin(n * p)]
            lines.append(alias(n * rotor_hz))
    return keep, np.column_stack(cols), lines


def tone(
    y: np.ndarray,
    sample_rate_hz: float,
    frequency_hz: float,
    edges: np.ndarray | None = None,
    n_rev: int = 10,
    n_overtones: int = 3,
    t0_s: float = 0.0,
) -> Tone:
    """Amplitude and phase of ``y`` at ``frequency_hz`` by a least-squares harmonic fit.

    The model holds a constant, the tone and its overtones ``k·f`` (k ≤ ``n_overtones``), and —
    when 1/rev ``edges`` are given — the n/rev harmonics (n ≤ ``n_rev``) in the azimuth, so rotor
    harmonics do not leak into a tone that is not a whole harmonic (vacuum tests at 10 Hz).
    A harmonic within one frequency-resolution bin (1/record length) of a tone component is
    left out: the tone stands for it.  The fit is over the whole excitation periods of the record
    (within the 1/rev edges when given).

    Raises
    ------
    InputError
        If the frequency is not positive or below one period per record.
    """
    y = np.asarray(y, dtype=float)
    if not np.isfinite(frequency_hz) or frequency_hz <= 0:
        raise InputError(f"tone frequency must be positive, got {frequency_hz}")
    t = t0_s + np.arange(y.size) / sample_rate_hz
    keep, basis, _ = tone_basis(t, np.isfinite(y), sample_rate_hz, t0_s, frequency_hz, edges,
                                n_rev, n_overtones)
    coef, *_ = np.linalg.lstsq(basis, y[keep], rcond=None)
    a, b = coef[1], coef[2]  # A cos(ωt + φ) = A cosφ cos ωt − A sinφ sin ωt
    return Tone(
        frequency_hz=float(frequency_hz),
        amplitude=float(np.hypot(a, b)),
        phase_deg=float(np.degrees(np.arctan2(-b, a))),
        mean=float(coef[0]),
    )


def wrap_deg(angle: float) -> float:
    """Wrap an angle to (−180°, 180°]."""
    w = (angle + 180.0) % 360.0 - 180.0
    return 180.0 if w == -180.0 else float(w)
