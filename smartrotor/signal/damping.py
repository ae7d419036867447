"""Damping and frequency of a single mode from a free decay (ring-down) record.

Methods (see ``docs/measurement.md`` for the derivations and the verification):

- :func:`moving_block` — the moving-block method (Hammond & Doggett 1975; Bousman & Winkler 1981):
  exact-frequency block transforms, log-magnitude slope, block length and fit window chosen
  automatically, the fit ending before the noise floor, the 2ω ripple removed by a model.
- :func:`matrix_pencil` — an independent cross-check (Hua & Sarkar 1990), a pole pair + DC.
- :func:`coulomb_envelope_fit` — viscous + Coulomb decay of the peak envelope,
  ``A(t) = (A₀ + b/s) e^{−st} − b/s``, ``s = ζω_n``, ``b = 2F_cω_n/(πk)`` (averaging of
  ``dA/dt = −ζω_n A − b``), which separates ζ from a friction moment.
- :func:`ringdown` — the whole analysis of one record: free-decay window, the three fits and a
  parametric-bootstrap uncertainty of the moving-block ζ.

Uncertainty is never taken from the regression standard error of the moving-block line (the
overlapping blocks are correlated); see :func:`zeta_scatter` for repeated records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from smartrotor.errors import InputError

#: a block is used while its transform exceeds this multiple of the transform of noise alone
SNR_END = 10.0
#: Relative floor of the running-sum block transform (rounding of the differences).
PRECISION_FLOOR = 1e-9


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


def _moving_max(x: np.ndarray, width: int) -> np.ndarray:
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
    f0 = dominant_frequency(seg, sample_rate_hz, hann=False)
    if not (np.isfinite(f0) and f0 * seg.size / sample_rate_hz >= 2.0):
        # e.g. a rubbing joint that holds the response from the cut on
        raise InputError(f"no oscillation after the drive is cut (dominant frequency {f0:.3g} "
                         "Hz: fewer than two cycles in the record; a stuck joint?)")
    period = max(2, int(round(sample_rate_hz / f0)))
    env = _moving_max(np.abs(seg), period)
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
    s = np.signbit(x)
    idx = np.flatnonzero(s[1:] != s[:-1])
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


@dataclass(frozen=True)
class MovingBlockResult:
    """Result of the moving-block analysis.

    Attributes
    ----------
    zeta : float
        Damping ratio ζ = σ/√(σ² + ω_d²).
    sigma : float
        Decay rate σ [1/s].
    frequency_hz : float
        Damped frequency, the analysis frequency [Hz].
    block_length_s : float
        Block length [s] (a whole number of periods).
    block_periods : int
        Periods per block.
    fit_start_s, fit_end_s : float
        First and last block start of the fit, from the record start [s].
    n_blocks : int
        Block positions fitted.
    """

    zeta: float
    sigma: float
    frequency_hz: float
    block_length_s: float
    block_periods: int
    fit_start_s: float
    fit_end_s: float
    n_blocks: int


def _block_transform(x: np.ndarray, omega_dt: float, nb: int) -> np.ndarray:
    """|Σ_{k=j}^{j+nb−1} x_k e^{−iωk Δt}| for every block start j (running sums)."""
    phasor = np.exp(-1j * omega_dt * np.arange(x.size))
    csum = np.concatenate([[0.0], np.cumsum(x * phasor)])
    return np.abs(csum[nb:] - csum[:-nb])


def moving_block(
    y: np.ndarray,
    sample_rate_hz: float,
    frequency_hz: float,
    noise: float,
    block_periods: int | None = None,
    t_offset_s: float = 0.0,
    ripple_iterations: int = 3,
) -> MovingBlockResult:
    """Moving-block damping estimate on a free decay that starts at the first sample.

    For blocks of ``N_b`` samples (a whole number of periods of the analysis frequency, which
    rejects a constant offset) the exact-frequency transform ``|F_j|`` is computed at every
    start j; ``ln|F_j| = −σ t_j + const + ripple``.  Blocks are used while ``|F_j|`` exceeds
    ``SNR_END`` times the transform of noise alone (``noise·√N_b``), so the fit ends before the
    noise floor.  Block length, unless given: a third of the usable decay, in whole periods, at
    least one period.  The ripple at 2ω (size ≈ ζ, reference page §9) is computed for the
    current estimate by applying the same transform to the fitted damped cosine and subtracted
    before refitting (``ripple_iterations`` times) — this keeps the estimate unbiased at ζ = 0.2
    where only a few ripple periods fit in the window.

    Parameters
    ----------
    y : numpy.ndarray
        Decay samples, offset removed [channel unit].
    sample_rate_hz : float
        Sample rate [Hz].
    frequency_hz : float
        Analysis frequency = damped frequency [Hz].
    noise : float
        Noise standard deviation [channel unit].
    block_periods : int, optional
        Periods per block (automatic if omitted).
    t_offset_s : float
        Time of the first sample from the record start, for reporting the window [s].
    ripple_iterations : int
        Ripple-correction passes (0: the classical fit).

    Raises
    ------
    InputError
        If fewer than two block positions lie above the noise floor.
    """
    y = np.asarray(y, dtype=float)
    dt = 1.0 / sample_rate_hz
    omega = 2.0 * np.pi * frequency_hz
    period_n = sample_rate_hz / frequency_hz
    if period_n < 2.5:
        raise InputError(f"frequency {frequency_hz:.4g} Hz too close to Nyquist for moving-block")
    # usable length: blocks of one period above the noise floor
    one = _block_transform(y, omega * dt, int(round(period_n)))
    # the block transform is a difference of running sums: below ~1e-9 of its largest value it
    # is rounding, not signal (a noise-free record decays into it)
    ok = one > max(SNR_END * noise * np.sqrt(period_n), PRECISION_FLOOR * one.max())
    usable = int(np.argmin(ok)) if not ok.all() else one.size
    usable_periods = (usable + period_n) / period_n
    if block_periods is None:
        block_periods = max(1, int(round(usable_periods / 3.0)))
    nb = max(2, int(round(block_periods * period_n)))
    mag = _block_transform(y, omega * dt, nb)
    above = mag > max(SNR_END * noise * np.sqrt(nb), PRECISION_FLOOR * mag.max())
    n_fit = int(np.argmin(above)) if not above.all() else mag.size
    if n_fit < 2:
        raise InputError("no block of the moving-block analysis lies above the noise floor")
    j = np.arange(n_fit)
    t = j * dt
    logm = np.log(mag[:n_fit])
    slope = np.polyfit(t, logm, 1)[0]
    sigma = -slope
    ts = np.arange(y.size) * dt
    for _ in range(ripple_iterations):
        env = np.exp(-sigma * ts)
        basis = np.column_stack([env * np.cos(omega * ts), env * np.sin(omega * ts)])
        coef, *_ = np.linalg.lstsq(basis[: n_fit + nb], y[: n_fit + nb], rcond=None)
        model = basis @ coef
        mlog = np.log(_block_transform(model, omega * dt, nb)[:n_fit])
        ripple = mlog + sigma * t
        slope = np.polyfit(t, logm - (ripple - ripple.mean()), 1)[0]
        sigma = -slope
    zeta = sigma / np.hypot(sigma, omega)
    return MovingBlockResult(
        zeta=float(zeta),
        sigma=float(sigma),
        frequency_hz=float(frequency_hz),
        block_length_s=nb * dt,
        block_periods=int(block_periods),
        fit_start_s=float(t_offset_s),
        fit_end_s=float(t_offset_s + t[-1]),
        n_blocks=int(n_fit),
    )


@dataclass(frozen=True)
class PencilResult:
    """Result of the matrix-pencil fit.

    Attributes
    ----------
    zeta : float
        Damping ratio.
    frequency_hz : float
        Damped frequency [Hz].
    sigma : float
        Decay rate [1/s].
    """

    zeta: float
    frequency_hz: float
    sigma: float


def matrix_pencil(
    y: np.ndarray,
    sample_rate_hz: float,
    frequency_hz: float | None = None,
    order: int = 3,
    samples_per_period: int = 20,
    max_samples: int = 800,
) -> PencilResult:
    """Matrix-pencil estimate of one damped mode (Hua & Sarkar 1990).

    The decay is decimated to about ``samples_per_period`` samples per period (at most
    ``max_samples``), arranged in a Hankel matrix with pencil parameter L = N/3, reduced by SVD to
    ``order`` poles (a conjugate pair plus a pole at DC for an offset) and the poles found as the
    eigenvalues of ``V₁⁺V₂``.  The pair nearest ``frequency_hz`` (or the largest-residue pair) is
    the mode.

    Raises
    ------
    InputError
        If no oscillatory pole is found.
    """
    y = np.asarray(y, dtype=float)
    step = 1
    if frequency_hz:
        step = max(1, int(sample_rate_hz / (samples_per_period * frequency_hz)))
    while y.size // step > max_samples:
        step += 1
    x = y[::step]
    dt = step / sample_rate_hz
    n = x.size
    L = max(order + 1, n // 3)
    if n - L < order + 1:
        raise InputError("decay too short for the matrix pencil")
    hankel = np.lib.stride_tricks.sliding_window_view(x, L + 1)  # (n-L, L+1)
    _, _, vh = np.linalg.svd(hankel, full_matrices=False)
    v = vh[:order].T  # (L+1, order)
    z = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    s = np.log(z.astype(complex)) / dt
    osc = s[s.imag > 1e-9]
    if osc.size == 0:
        raise InputError("matrix pencil found no oscillatory pole")
    if frequency_hz:
        pole = osc[np.argmin(np.abs(osc.imag - 2 * np.pi * frequency_hz))]
    else:
        pole = osc[np.argmax(np.abs(z[s.imag > 1e-9]))]
    sigma, omega_d = -pole.real, pole.imag
    return PencilResult(
        zeta=float(sigma / np.hypot(sigma, omega_d)),
        frequency_hz=float(omega_d / (2 * np.pi)),
        sigma=float(sigma),
    )


@dataclass(frozen=True)
class CoulombFit:
    """Viscous + Coulomb envelope fit of a free decay.

    Attributes
    ----------
    zeta : float
        Viscous damping ratio ζ.
    friction_rate : float
        ``b`` = 2F_cω_n/(πk), the linear envelope decay rate due to friction [channel unit/s].
    friction_amplitude : float
        ``F_c/k`` = πb/(2ω_n), the friction moment over the stiffness [channel unit] (the
        half-width of the dead band; peaks fall by 2F_c/k per half cycle under friction alone).
    frequency_hz : float
        Damped frequency from the half-cycle spacing [Hz].
    amplitude0 : float
        Fitted envelope at the first peak [channel unit].
    offset : float
        Fitted equilibrium [channel unit].
    n_peaks : int
        Half-cycle peaks used (:func:`coulomb_envelope_fit`) or half cycles of motion in the
        fitted waveform (:func:`coulomb_waveform_fit`).
    zeta_std, friction_amplitude_std : float
        Standard uncertainties of ζ and of ``F_c/k`` from the fit's Jacobian and the residual
        variance (white noise, independent samples); NaN where not computed.
    method : str
        ``"peaks"`` or ``"waveform"``.
    rms_residual : float
        Root-mean-square residual of the fit [channel unit].
    """

    zeta: float
    friction_rate: float
    friction_amplitude: float
    frequency_hz: float
    amplitude0: float
    offset: float
    n_peaks: int
    zeta_std: float = float("nan")
    friction_amplitude_std: float = float("nan")
    method: str = "peaks"
    rms_residual: float = float("nan")


def half_cycle_peaks(
    y: np.ndarray, sample_rate_hz: float, offset: float, min_amplitude: float
) -> tuple[np.ndarray, np.ndarray]:
    """Signed extrema between successive crossings of ``offset`` (parabolic refinement).

    A crossing counts when the signal passes from below ``-min_amplitude/2`` to above
    ``+min_amplitude/2`` about ``offset`` or back (hysteresis), so noise about a value near the
    offset — a joint stuck close to its equilibrium — does not split a half cycle.

    Returns
    -------
    times : numpy.ndarray
        Peak times from the first sample [s].
    values : numpy.ndarray
        Peak values [channel unit]; stops at the first peak below ``min_amplitude``.
    """
    x = np.asarray(y, dtype=float) - offset
    band = 0.5 * min_amplitude
    state = np.where(x > band, 1, np.where(x < -band, -1, 0))
    held = state.copy()
    last = 0
    for i, v in enumerate(state):               # hold the last definite side in the band
        if v:
            last = v
        held[i] = last
    if held[0] == 0 and np.any(held):
        held[: np.flatnonzero(held)[0]] = held[np.flatnonzero(held)[0]]
    s = held < 0
    cross = np.flatnonzero(s[1:] != s[:-1]) + 1
    bounds = np.concatenate([[0], cross, [x.size]])
    times, values = [], []
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if b - a < 3:
            continue
        seg = np.abs(x[a:b])
        if seg.max() < min_amplitude:
            break
        k = int(np.argmax(seg)) + a
        # least-squares parabola over ±0.1 period: averages the noise that a bare maximum
        # would pick up (a bias of ~1.5σ, large late in the decay)
        # (0.2 of the half cycle; a segment that ends in a stuck tail is no half cycle, so its
        # length is taken as at most three times the rise to its peak)
        h = max(1, int(round(0.2 * min(b - a, 3 * (k - a) + 2))))
        lo, hi = max(0, k - h), min(x.size, k + h + 1)
        kk = np.arange(lo, hi) - k
        if kk.size >= 3:
            c2, c1, c0 = np.linalg.lstsq(np.vander(kk, 3), x[lo:hi], rcond=None)[0]
            frac = -c1 / (2 * c2) if c2 != 0 else 0.0
            if abs(frac) > h:
                frac = 0.0
            val = c0 + c1 * frac + c2 * frac * frac
        else:                                   # a peak at the record's edge
            frac, val = 0.0, float(x[k])
        times.append((k + frac) / sample_rate_hz)
        values.append(val + offset)
    return np.asarray(times), np.asarray(values)


def coulomb_envelope_fit(
    y: np.ndarray, sample_rate_hz: float, noise: float, offset_guess: float = 0.0
) -> CoulombFit:
    """Fit ``A(t) = (A₀ + b/s)e^{−st} − b/s`` to the half-cycle peaks of a free decay.

    The signed peaks ``p_k = c + (−1)^k A(t_k)`` are fitted jointly for ``A₀``, ``s = ζω_n``,
    ``b ≥ 0`` and the equilibrium ``c`` (under friction the motion sticks away from
    equilibrium, so the final value does not give ``c``).  ω_d comes from the half-cycle spacing
    π/ω_d, ω_n = √(ω_d² + s²), ζ = s/ω_n.  Peaks are used while above 10·noise, and the first
    half cycle is skipped (it may still carry the forced response).

    Raises
    ------
    InputError
        With fewer than five usable peaks.
    """
    from scipy.optimize import least_squares

    first_t, first_p = half_cycle_peaks(y, sample_rate_hz, offset_guess, 10.0 * noise)
    t, p = first_t[1:], first_p[1:]
    if t.size < 5:
        raise InputError("fewer than five half-cycle peaks above the noise for the Coulomb fit")
    half = np.polyfit(np.arange(t.size), t, 1)[0]
    omega_d = np.pi / half
    t = t - t[0]
    sign = np.where(p[0] >= offset_guess, 1.0, -1.0) * (-1.0) ** np.arange(t.size)
    a0 = abs(p[0] - offset_guess)
    rate0 = max(np.log(a0 / max(abs(p[-1] - offset_guess), 1e-12 * a0)) / max(t[-1], 1e-12), 1e-6)

    def resid(q: np.ndarray) -> np.ndarray:
        amp0, s_, b_, c_ = q
        s_ = max(s_, 1e-12)
        env = (amp0 + b_ / s_) * np.exp(-s_ * t) - b_ / s_
        return c_ + sign * env - p

    sol = least_squares(
        resid,
        x0=[a0, 0.5 * rate0, 0.1 * a0 * rate0, offset_guess],
        bounds=([0.0, 0.0, 0.0, -np.inf], [np.inf, np.inf, np.inf, np.inf]),
        x_scale=[a0, rate0, a0 * rate0, a0],
    )
    amp0, s_, b_, c_ = sol.x
    omega_n = np.hypot(omega_d, s_)
    return CoulombFit(
        zeta=float(s_ / omega_n),
        friction_rate=float(b_),
        friction_amplitude=float(_dead_band(b_, s_, omega_d)),
        frequency_hz=float(omega_d / (2 * np.pi)),
        amplitude0=float(amp0),
        offset=float(c_),
        n_peaks=int(t.size),
        method="peaks",
        rms_residual=float(np.sqrt(np.mean(sol.fun**2))),
    )


def _dead_band(b: float, s: float, omega_d: float) -> float:
    """``F_c/k`` from the envelope's ``b`` and ``s``: ``(b/s) tanh(sπ/(2ω_d))``.

    At the turning points of the single-mode oscillator with viscous and Coulomb damping the
    amplitudes obey ``A_{k+1} = q A_k − (1 + q) F_c/k`` exactly (``q = e^{−sπ/ω_d}``), which is
    the envelope ``(A₀ + b/s)e^{−st} − b/s`` sampled at the half periods when
    ``b/s = (F_c/k)(1 + q)/(1 − q)``.  For light damping this is the averaged
    ``F_c/k = πb/(2ω_n)``; at ζ = 0.2 the two differ by 1.4 %.
    """
    if s <= 0:
        return float(np.pi * b / (2.0 * omega_d))
    return float(b / s * np.tanh(s * np.pi / (2.0 * omega_d)))


def coulomb_decay(t: np.ndarray, t1: float, u1: float, omega_d: float, zeta: float,
                  friction_amplitude: float, offset: float,
                  max_half_cycles: int | None = None) -> np.ndarray:
    """Free decay of a single mode with viscous and Coulomb damping, from a turning point.

    ``x'' + 2ζω_n x' + ω_n² (x − c) + ω_n² Δ sgn(x') = 0`` (Δ = F_c/k the friction moment over
    the stiffness), at rest at ``x(t1) = c + u1``.  Each half cycle between turning points is
    the viscous solution about the equilibrium shifted by ``Δ`` against the motion::

        u(τ) = e_k + (u_k − e_k) e^{−ζω_n τ} (cos ω_d τ + (ζω_n/ω_d) sin ω_d τ),  e_k = Δ sgn(u_k)

    for ``0 ≤ τ ≤ π/ω_d``, so the turning points obey ``u_{k+1} = e_k − q (u_k − e_k)``,
    ``q = e^{−πζ/√(1−ζ²)}``, and lie on the envelope ``(A₀ + b/s) e^{−st} − b/s``.  The motion
    stops for good at the first turning point with ``|u_k| ≤ Δ`` (the spring cannot overcome
    the static friction).

    Parameters
    ----------
    t : numpy.ndarray
        Times [s]; within the half cycle before ``t1`` the motion that arrives at the first
        turning point (the same law backwards), before that its start.
    t1, u1 : float
        Time [s] and displacement from the equilibrium [channel unit] of the first turning point.
    omega_d : float
        Damped circular frequency [rad/s].
    zeta : float
        Viscous damping ratio ζ (0 ≤ ζ < 1).
    friction_amplitude : float
        Δ = F_c/k [channel unit] (≥ 0).
    offset : float
        Equilibrium c [channel unit].
    max_half_cycles : int, optional
        Stop the motion after this many half cycles even if the spring could still overcome
        the friction (the fit uses it to try each number of half cycles the record may show:
        with the stopping rule alone the fitted model jumps by a half cycle as Δ crosses a
        turning amplitude, which leaves local minima).

    Returns
    -------
    numpy.ndarray
        ``x(t)`` [channel unit].
    """
    t = np.asarray(t, dtype=float)
    zeta = min(max(zeta, 0.0), 0.999)
    delta = max(friction_amplitude, 0.0)
    wn = omega_d / np.sqrt(1.0 - zeta * zeta)
    half = np.pi / omega_d
    q = np.exp(-zeta * wn * half)
    tau = np.maximum(t - t1, 0.0)
    k_of = np.floor(tau / half).astype(int)
    k_max = int(k_of.max()) + 1 if k_of.size else 1
    starts = np.empty(k_max + 1)
    starts[0] = u1
    stuck_at = k_max + 1
    for k in range(k_max):
        u = starts[k]
        if abs(u) <= delta or (max_half_cycles is not None and k >= max_half_cycles):
            stuck_at = k
            starts[k + 1:] = u
            break
        e = np.copysign(delta, u)
        starts[k + 1] = e - q * (u - e)
    k = np.minimum(k_of, k_max)
    u_k = starts[k]
    e_k = np.copysign(delta, u_k)
    r = tau - k * half
    shape = np.exp(-zeta * wn * r) * (np.cos(omega_d * r) + zeta * wn / omega_d
                                      * np.sin(omega_d * r))
    u = e_k + (u_k - e_k) * shape
    u = np.where(k >= stuck_at, starts[min(stuck_at, k_max)], u)
    before = t < t1
    if before.any():
        # the half cycle that arrives at the first turning point (the recurrence backwards),
        # so that the model is smooth through t1 and samples just before it fit too
        e_prev = -np.copysign(delta, u1)
        u_prev = e_prev - (u1 - e_prev) / q
        r = np.maximum(t[before] - t1, -half) + half
        u[before] = e_prev + (u_prev - e_prev) * np.exp(-zeta * wn * r) * (
            np.cos(omega_d * r) + zeta * wn / omega_d * np.sin(omega_d * r))
    return offset + u


def coulomb_waveform_fit(
    y: np.ndarray, sample_rate_hz: float, noise: float, offset_guess: float = 0.0,
    min_half_cycles: int = 3,
) -> CoulombFit:
    """Fit the viscous + Coulomb single-mode decay to every sample of a free decay.

    The model is :func:`coulomb_decay` (six parameters: time and value of the first turning
    point, ω_d, ζ, Δ = F_c/k, equilibrium c), whose turning points lie exactly on the envelope
    ``A(t) = (A₀ + b/s)e^{−st} − b/s`` of :func:`coulomb_envelope_fit`; fitting the waveform
    instead of the peaks uses all the samples, which is what a heavily damped or strongly
    rubbing decay needs (ζ = 0.2 with friction: two to five half cycles before the flap
    sticks).  Least squares from the first turning point (the decay before it may carry the
    forced response) to the end of ``y``; the starting values come from the half-cycle peaks
    (``A_{k+1} = q A_k − (1 + q)Δ`` by linear regression).  The uncertainties are those of the
    regression (Jacobian and residual variance): the samples' noise is independent, unlike the
    overlapping blocks of the moving block.

    Parameters
    ----------
    y : numpy.ndarray
        Free decay [channel unit] (starting near its first peak).
    sample_rate_hz : float
        Sample rate [Hz].
    noise : float
        Noise standard deviation [channel unit].
    offset_guess : float
        A first guess of the equilibrium [channel unit].
    min_half_cycles : int
        Fewest turning points above three times the noise accepted (the first included; the
        motion has one more half cycle, to where it sticks).

    Raises
    ------
    InputError
        With fewer than ``min_half_cycles`` turning points above the noise (too few cycles to
        separate the viscous from the Coulomb decrement).
    """
    from scipy.optimize import least_squares

    y = np.asarray(y, dtype=float)
    t_all = np.arange(y.size) / sample_rate_hz
    tp, pp = half_cycle_peaks(y, sample_rate_hz, offset_guess, 3.0 * noise)
    if tp.size < min_half_cycles:
        raise InputError(f"{tp.size} turning point(s) above the noise: too few cycles for the "
                         f"viscous + Coulomb fit (need {min_half_cycles})")
    amp = np.abs(pp - offset_guess)
    spacing = np.diff(tp)
    half = float(np.median(spacing))
    omega_d = np.pi / half
    # starting values of (ζ, Δ) from A_{k+1} = q A_k − (1 + q)Δ on the peaks: the first two
    # pairs exactly, a regression over the pairs but the last (where the motion may stick on
    # the same side), and a viscous decay (Δ = 0)
    guesses = []
    if amp.size >= 3 and amp[0] > amp[1]:
        q_ = (amp[1] - amp[2]) / (amp[0] - amp[1])
        guesses.append((q_, q_ * amp[0] - amp[1]))
    if amp.size >= 4:
        q_, minus_d = np.polyfit(amp[:-2], amp[1:-1], 1)
        guesses.append((q_, -minus_d))
    guesses.append((amp[1] / amp[0], 0.0))

    def start(q_: float, d_: float) -> tuple[float, float]:
        q_ = float(np.clip(q_, 1e-3, 0.999))
        lq = -np.log(q_) / np.pi                    # = ζ/√(1−ζ²)
        return (float(np.clip(lq / np.sqrt(1.0 + lq * lq), 1e-4, 0.95)),
                float(np.clip(d_ / (1.0 + q_), 0.0, amp[0])))

    # the fit: from the first turning point to the end of the record
    i1 = max(int(round(tp[0] * sample_rate_hz)) - 1, 0)
    t, yy = t_all[i1:], y[i1:]
    a0 = float(amp[0])
    lower = [tp[0] - 0.25 * half, -np.inf, 0.5 * omega_d, 0.0, 0.0, offset_guess - a0]
    upper = [tp[0] + 0.25 * half, np.inf, 2.0 * omega_d, 0.95, a0, offset_guess + a0]
    scale = [0.05 * half, a0, 0.05 * omega_d, 0.05, 0.05 * a0, 0.05 * a0]

    def fit(x0: np.ndarray, n_half: int | None):
        x0 = np.clip(x0, np.asarray(lower) + 1e-12, np.asarray(upper) - 1e-12)
        return least_squares(lambda p: coulomb_decay(t, *p, max_half_cycles=n_half) - yy,
                             x0=x0, bounds=(lower, upper), x_scale=scale)

    # each starting value with the stopping rule alone, then each plausible number of half
    # cycles before the flap sticks from the best (with the stopping rule alone, the model
    # jumps by a half cycle as Δ crosses a turning amplitude: local minima); the best kept
    sol, best = None, None
    for q_, d_ in guesses:
        z_, dl_ = start(q_, d_)
        trial = fit(np.array([tp[0], pp[0] - offset_guess, omega_d, z_, dl_, offset_guess]),
                    None)
        if sol is None or trial.cost < sol.cost:
            sol = trial
    x_best = sol.x
    for n_half in (tp.size - 1, tp.size, tp.size + 1, tp.size + 2):
        if n_half < 2:
            continue
        trial = fit(x_best, n_half)
        if trial.cost < sol.cost * (1 - 1e-9):
            sol, best = trial, n_half
    t1, u1, wd, zeta, delta, c = sol.x
    dof = max(t.size - sol.x.size, 1)
    s2 = float(np.sum(sol.fun**2)) / dof
    try:
        cov = np.linalg.inv(sol.jac.T @ sol.jac) * s2
        zeta_std, delta_std = float(np.sqrt(cov[3, 3])), float(np.sqrt(cov[4, 4]))
    except np.linalg.LinAlgError:
        zeta_std = delta_std = float("nan")
    wn = wd / np.sqrt(1.0 - zeta * zeta)
    s_ = zeta * wn
    q = np.exp(-s_ * np.pi / wd)
    beta = delta * (1.0 + q) / (1.0 - q) if q < 1 else 0.0
    model = coulomb_decay(t, t1, u1, wd, zeta, delta, c, max_half_cycles=best)
    moving = np.abs(np.diff(model)) > 0
    n_half = int(round(np.sum(moving) / (sample_rate_hz * np.pi / wd))) if moving.any() else 0
    return CoulombFit(
        zeta=float(zeta),
        friction_rate=float(beta * s_),
        friction_amplitude=float(delta),
        frequency_hz=float(wd / (2 * np.pi)),
        amplitude0=float(abs(u1)),
        offset=float(c),
        n_peaks=n_half,
        zeta_std=zeta_std,
        friction_amplitude_std=delta_std,
        method="waveform",
        rms_residual=float(np.sqrt(np.mean(sol.fun**2))),
    )


@dataclass(frozen=True)
class RingdownResult:
    """Everything measured on one ring-down record.

    Attributes
    ----------
    zeta : float
        ζ by moving block (the primary result).
    frequency_hz : float
        Damped frequency [Hz] (zero crossings).
    moving_block : MovingBlockResult
        Details of the moving-block fit.
    cross_check : PencilResult | None
        Matrix-pencil result (None if it failed).
    coulomb : CoulombFit | None
        Viscous + Coulomb envelope fit (None if too few peaks).
    zeta_std_bootstrap : float
        Standard deviation of the moving-block ζ over a parametric bootstrap (the fitted decay
        plus fresh noise of the measured level) [-].
    window : DecayWindow
        The free-decay window.
    warnings : list[str]
        Problems that did not stop the analysis.
    """

    zeta: float
    frequency_hz: float
    moving_block: MovingBlockResult
    cross_check: PencilResult | None
    coulomb: CoulombFit | None
    zeta_std_bootstrap: float
    window: DecayWindow
    warnings: list[str] = field(default_factory=list)


def ringdown(
    y: np.ndarray,
    sample_rate_hz: float,
    drive: np.ndarray | None = None,
    n_bootstrap: int = 20,
    seed: int = 0,
) -> RingdownResult:
    """Analyse a ring-down record: free-decay window, moving block, matrix pencil, Coulomb fit.

    Parameters
    ----------
    y : numpy.ndarray
        Response samples (e.g. flap angle) [channel unit].
    sample_rate_hz : float
        Sample rate [Hz].
    drive : numpy.ndarray, optional
        Drive channel; the decay starts after it is cut.
    n_bootstrap : int
        Parametric-bootstrap replicas for ``zeta_std_bootstrap`` (0 skips it).
    seed : int
        Seed of the bootstrap noise.

    Raises
    ------
    InputError
        If no usable free decay is found.
    """
    win, seg, zc_end, f_d, mb = _decay_estimate(y, sample_rate_hz, drive)
    _check_decays(mb, seg.size / sample_rate_hz)
    warnings: list[str] = []
    try:
        mp = matrix_pencil(seg[:zc_end], sample_rate_hz, f_d)
    except InputError as exc:
        mp = None
        warnings.append(f"matrix pencil: {exc}")
    cf = None
    # the viscous + Coulomb fit on the waveform (the decay and a period of what follows, where
    # a rubbing joint sticks); on the half-cycle peaks if the waveform fit cannot be made
    period = max(2, int(round(sample_rate_hz / f_d)))
    tail = np.asarray(y[win.start:min(win.stop + period, len(y))], dtype=float) - win.offset
    try:
        cf = coulomb_waveform_fit(tail, sample_rate_hz, win.noise)
    except InputError as exc:
        warnings.append(f"coulomb waveform fit: {exc}")
        try:
            cf = coulomb_envelope_fit(seg, sample_rate_hz, win.noise)
        except InputError as exc2:
            warnings.append(f"coulomb fit: {exc2}")
    std = float("nan")
    if n_bootstrap > 1:
        rng = np.random.default_rng(seed)
        model = _decay_model(seg, sample_rate_hz, f_d, mb.sigma, seg.size)
        reps = []
        for _ in range(n_bootstrap):
            replica = model + rng.normal(0.0, win.noise, seg.size)
            try:
                reps.append(moving_block(replica, sample_rate_hz, f_d, win.noise,
                                         block_periods=mb.block_periods).zeta)
            except InputError:
                continue
        if len(reps) > 1:
            std = float(np.std(reps, ddof=1))
    return RingdownResult(
        zeta=mb.zeta,
        frequency_hz=f_d,
        moving_block=mb,
        cross_check=mp,
        coulomb=cf,
        zeta_std_bootstrap=std,
        window=win,
        warnings=warnings,
    )


#: the amplitude must fall by at least this fraction over the free-decay window (else no ζ)
MIN_DECAY = 0.1


def _check_decays(mb: MovingBlockResult, duration_s: float) -> None:
    """Refuse a "free decay" whose envelope does not fall (a driven or self-excited oscillation).

    The moving block fits an exponential to the block amplitudes whatever they do: a constant
    oscillation gives ζ ≈ 0 and a growing one ζ < 0, each with a plausible interval.  A ring-down
    whose amplitude falls by less than :data:`MIN_DECAY` over its whole free-decay window
    (``exp(-σ T) > 0.9``) fixes no damping ratio.

    Raises
    ------
    InputError
        Naming the decay rate found and what it means.
    """
    change = 1.0 - math.exp(-mb.sigma * duration_s) if math.isfinite(mb.sigma) else math.nan
    if change >= MIN_DECAY:
        return
    if change <= -MIN_DECAY:
        what = f"grows by {-100 * change:.3g} %"
    elif math.isfinite(change):
        what = f"stays nearly constant (it changes by only {100 * change:+.3g} %)"
    else:
        what = "has no decay rate"
    raise InputError(
        f"no free decay after the drive cut: over the {duration_s:.4g} s analysed the "
        f"amplitude {what} (decay rate {mb.sigma:.3g} 1/s, moving-block zeta {mb.zeta:.3g}); "
        f"a ring-down must fall by at least {100 * MIN_DECAY:g} % to fix zeta (is the drive "
        "really cut, or the system self-excited?)")


def _decay_estimate(y: np.ndarray, sample_rate_hz: float, drive: np.ndarray | None,
                    window: DecayWindow | None = None
                    ) -> tuple[DecayWindow, np.ndarray, int, float, MovingBlockResult]:
    """Window, offset-free decay, end of the strong part, frequency and moving block of a record.

    The steps of :func:`ringdown` that give its primary ζ, shared with :func:`zeta_bootstrap` so
    that the replicas go through the same estimator (with ``window`` given, that window).
    """
    win = free_decay_window(y, sample_rate_hz, drive) if window is None else window
    seg = np.asarray(y[win.start:win.stop], dtype=float) - win.offset
    # frequency from zero crossings over the part well above the noise
    env = _moving_max(np.abs(seg), max(2, int(sample_rate_hz / win.frequency_hz)))
    strong = np.flatnonzero(env > 10.0 * win.noise)
    zc_end = int(strong[-1]) + 1 if strong.size else seg.size
    try:
        f_d = zero_crossing_frequency(seg[:zc_end], sample_rate_hz,
                                      frequency_hz=win.frequency_hz)
    except InputError:
        # a short decay (heavy damping, or a joint that sticks after a few half cycles): fewer
        # than three crossings well above the noise.  The crossings of the whole window include
        # those of the noise at its end (ζ = 0.3 at 20 kHz: a quarter of the records came out
        # 15-25 % high in frequency, ζ as much low); the least-squares damped cosine of the
        # window weighs every sample by the decay's amplitude instead
        zc_end = seg.size
        starts = [win.frequency_hz]
        try:
            starts.append(zero_crossing_frequency(seg, sample_rate_hz,
                                                  frequency_hz=win.frequency_hz))
        except InputError:
            pass
        f_d = damped_cosine_frequency(seg, sample_rate_hz, starts)
    t_start = win.start / sample_rate_hz
    mb = moving_block(seg, sample_rate_hz, f_d, win.noise, t_offset_s=t_start)
    return win, seg, zc_end, f_d, mb


def damped_cosine_frequency(seg: np.ndarray, sample_rate_hz: float,
                            starts: list[float]) -> float:
    """Damped frequency [Hz] of the least-squares damped cosine ``A e^{−σt} cos(2πft + φ)``.

    The maximum-likelihood frequency of one decaying mode in white noise: amplitude and phase
    are linear (solved for each trial); ``f`` and ``σ`` are fitted from the best of the
    starting frequencies at light, medium and heavy damping (the lowest residual).

    Parameters
    ----------
    seg : numpy.ndarray
        Offset-free decay samples [channel unit].
    sample_rate_hz : float
        Sample rate [Hz].
    starts : list of float
        Starting frequencies [Hz] (e.g. spectral and zero-crossing estimates).
    """
    from scipy.optimize import least_squares

    seg = np.asarray(seg, dtype=float)
    ts = np.arange(seg.size) / sample_rate_hz
    nyquist = 0.5 * sample_rate_hz

    def resid(p: np.ndarray) -> np.ndarray:
        e = np.exp(-p[1] * ts)
        basis = np.column_stack([e * np.cos(2 * np.pi * p[0] * ts),
                                 e * np.sin(2 * np.pi * p[0] * ts)])
        coef, *_ = np.linalg.lstsq(basis, seg, rcond=None)
        return basis @ coef - seg

    trials = [(float(np.sum(resid(np.array([f0, 2 * np.pi * f0 * z0])) ** 2)), f0, z0)
              for f0 in starts if np.isfinite(f0) and 0 < f0 < nyquist
              for z0 in (0.05, 0.15, 0.3)]
    if not trials:
        return float(starts[0])
    _, f0, z0 = min(trials)                 # the basin: the best start, then one fit from it
    try:
        sol = least_squares(resid, [f0, 2 * np.pi * f0 * z0],
                            bounds=([0.5 * f0, 0.0], [min(2.0 * f0, nyquist), 4 * np.pi * f0]))
    except (ValueError, np.linalg.LinAlgError):
        return float(f0)
    return float(sol.x[0])


def _decay_model(seg: np.ndarray, sample_rate_hz: float, frequency_hz: float, sigma: float,
                 length: int) -> np.ndarray:
    """Damped cosine at ``sigma``, ``frequency_hz`` fitted to ``seg``, over ``length`` samples."""
    ts = np.arange(length) / sample_rate_hz
    omega = 2 * np.pi * frequency_hz
    e = np.exp(-sigma * ts)
    basis = np.column_stack([e * np.cos(omega * ts), e * np.sin(omega * ts)])
    coef, *_ = np.linalg.lstsq(basis[:seg.size], seg, rcond=None)
    return basis @ coef


@dataclass(frozen=True)
class ZetaBootstrap:
    """The moving-block estimator's own bias and spread on one record.

    Attributes
    ----------
    zeta : float
        Moving-block ζ of the record (the ζ the replicas are made at).
    bias : float
        Mean of the replicas' estimates minus ``zeta``: what the estimator adds at this ζ,
        frequency, noise, sample rate and record length (subtract it to correct the record).
    std : float
        Standard deviation of the replicas' estimates: the uncertainty of one estimate.
    n : int
        Replicas that gave an estimate.
    """

    zeta: float
    bias: float
    std: float
    n: int


def zeta_bootstrap(y: np.ndarray, sample_rate_hz: float, drive: np.ndarray | None = None,
                   n: int = 100, seed: int = 0) -> ZetaBootstrap:
    """Parametric bootstrap of the moving-block ζ of a ring-down record.

    The record's free decay (from the start of the window to the end of the record) is
    replaced by the fitted damped cosine (the record's ζ, frequency, amplitude and phase) plus
    fresh white noise of the record's level; every replica goes through the estimator of
    :func:`ringdown` on the record's decay window (zero-crossing frequency, automatic block
    length, moving block; the window itself, set by the drive cut and the noise level, is
    kept).  The mean error of the
    replicas is the estimator's bias at this record's conditions, their spread the uncertainty
    of one estimate — both what repeats alone (two or three records) cannot give.

    Parameters
    ----------
    y : numpy.ndarray
        Response samples [channel unit].
    sample_rate_hz : float
        Sample rate [Hz].
    drive : numpy.ndarray, optional
        Drive channel (as for :func:`ringdown`).
    n : int
        Replicas.
    seed : int
        Seed of the noise.

    Raises
    ------
    InputError
        If the record itself has no usable decay, or fewer than two replicas give one.
    """
    y = np.asarray(y, dtype=float)
    win, seg, _, f_d, mb = _decay_estimate(y, sample_rate_hz, drive)
    model = _decay_model(seg, sample_rate_hz, f_d, mb.sigma, y.size - win.start)
    rng = np.random.default_rng(seed)
    reps = []
    for _ in range(n):
        replica = y.copy()
        replica[win.start:] = win.offset + model + rng.normal(0.0, win.noise, model.size)
        try:
            reps.append(_decay_estimate(replica, sample_rate_hz, drive, win)[4].zeta)
        except InputError:
            continue
    if len(reps) < 2:
        raise InputError("parametric bootstrap: fewer than two replicas gave a decay")
    z = np.asarray(reps)
    return ZetaBootstrap(zeta=mb.zeta, bias=float(z.mean() - mb.zeta),
                         std=float(z.std(ddof=1)), n=int(z.size))


def zeta_scatter(zetas: np.ndarray) -> tuple[float, float, int]:
    """Mean, sample standard deviation and count of ζ over repeated ring-downs.

    This — not a regression standard error — is the uncertainty of ζ (reference page §9: the
    regression error of overlapping blocks understates the scatter about 16×).
    """
    z = np.asarray(zetas, dtype=float)
    z = z[np.isfinite(z)]
    if z.size == 0:
        return float("nan"), float("nan"), 0
    std = float(np.std(z, ddof=1)) if z.size > 1 else float("nan")
    return float(np.mean(z)), std, int(z.size)
