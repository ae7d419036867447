"""The whole analysis of one ring-down record and the uncertainty of its ζ.

Free-decay window, the moving block, the matrix-pencil cross-check and the viscous + Coulomb
fits, and a parametric-bootstrap uncertainty of the moving-block ζ; :func:`zeta_scatter` for
repeated records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from smartrotor.errors import InputError
from smartrotor.signal.damping.blocks import MovingBlockResult, moving_block
from smartrotor.signal.damping.coulomb import CoulombFit, coulomb_envelope_fit, coulomb_waveform_fit
from smartrotor.signal.damping.pencil import PencilResult, matrix_pencil
from smartrotor.signal.damping.window import (
    DecayWindow,
    free_decay_window,
    moving_max,
    zero_crossing_frequency,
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
    env = moving_max(np.abs(seg), max(2, int(sample_rate_hz / win.frequency_hz)))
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
