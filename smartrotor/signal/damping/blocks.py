"""The moving-block method (Hammond & Doggett 1975; Bousman & Winkler 1981).

Exact-frequency block transforms, log-magnitude slope, block length and fit window chosen
automatically, the fit ending before the noise floor, the 2ω ripple removed by a model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smartrotor.errors import InputError

#: a block is used while its transform exceeds this multiple of the transform of noise alone
SNR_END = 10.0
#: Relative floor of the running-sum block transform (rounding of the differences).
PRECISION_FLOOR = 1e-9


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
    if not (np.isfinite(frequency_hz) and frequency_hz > 0):
        raise InputError(f"moving block needs a positive decay frequency (got {frequency_hz})")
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
