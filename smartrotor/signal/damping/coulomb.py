"""Viscous + Coulomb decay: the peak envelope, the exact waveform, the dead band.

``A(t) = (A₀ + b/s) e^{−st} − b/s``, ``s = ζω_n``, ``b = 2F_cω_n/(πk)`` (averaging of
``dA/dt = −ζω_n A − b``) separates ζ from a friction moment; the waveform fit solves the
stick-slip decay exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smartrotor.errors import InputError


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
        # inside the bounds by a margin relative to their width (an absolute 1e-12 crossed
        # them for a decay of amplitude 1e-12: scipy refused the start)
        lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        margin = np.where(np.isfinite(hi - lo), np.minimum(1e-12, 1e-9 * (hi - lo)), 1e-12)
        x0 = np.clip(x0, lo + margin, hi - margin)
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
