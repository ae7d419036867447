"""The matrix-pencil cross-check of a free decay (Hua & Sarkar 1990): a pole pair + DC."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from smartrotor.errors import InputError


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
    ``max_samples``; never below 4 samples per period, the first ``max_samples`` of a longer
    decay then), arranged in a Hankel matrix with pencil parameter L = N/3, reduced by SVD to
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
    cap = None
    if frequency_hz:
        step = max(1, int(sample_rate_hz / (samples_per_period * frequency_hz)))
        # never fewer than 4 samples per period: decimated further, without a filter, the
        # mode aliases (a long, lightly damped decay gave 18.8 Hz for 40 Hz)
        cap = max(step, int(sample_rate_hz / (4.0 * frequency_hz)))
    while y.size // step > max_samples and (cap is None or step < cap):
        step += 1
    x = y[::step][:max_samples]          # then the first (strongest) part of the decay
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
