"""The ac-bias bender drive (paper sec. V.C, Fig. 22) and the depoling guard.

The circuit splits a sine ``S(t) = A sin(theta)``, ``A = sqrt(2) V_rms``, ``theta = omega t + phi``,
into two signals:

- ``S1`` (sheets on the top side of the shim) is amplified by ``N`` during the positive half cycle,
- ``S2`` (sheets on the bottom side) is amplified by ``N`` during the negative half cycle,

so that each sheet sees the large voltage only while it is driven *along* its polarization and
never more than the unamplified ``A`` against it::

    S1 = S + (N - 1) A max(sin theta, 0)        S2 = S + (N - 1) A min(sin theta, 0)

Sign convention of the fields (see ``smartrotor.physics.structure.bender``): a top sheet is driven
along its polarization by a positive voltage, a bottom sheet by a negative one ("equal but opposite
fields", paper sec. II).  Hence the field against the polarization peaks at ``A / t`` on every
sheet, whatever ``N`` is, and the along-polarization field peaks at ``N A / t``.

For a bender whose top and bottom halves are mirror images the induced moment is proportional to
``S1 + S2 = (N + 1) S``: a pure sine again, with no offset and ``(N + 1) / 2`` times the moment of
the pure-sine drive (``S1 = S2 = S``) of the same input rms.  For ``N = 3`` this is 2 -- the
doubling of stroke and force reported by the paper (V13; not tuned to).  Each signal alone has a
mean and even harmonics (Fourier series of the half-wave rectified sine); they cancel between the
two halves of a symmetric bender and are kept by :func:`ac_bias_harmonics` for asymmetric ones.

References
----------
Koratkar, N. A. and Chopra, I., "Analysis and Testing of Mach-Scaled Rotor with Trailing-Edge
Flaps", AIAA J. 38(7), 2000, sec. V.C.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from smartrotor.errors import InputError
from smartrotor.units import METRE_PER_MIL

Array = NDArray[np.float64]

#: signal names in the order used for load vectors and harmonic arrays
SIGNALS = ("s1", "s2")


def _check_drive(v_rms: float, n: float) -> None:
    if not (isinstance(v_rms, (int, float, np.floating)) and math.isfinite(v_rms) and v_rms >= 0):
        raise InputError(f"voltage_rms must be a finite number >= 0 V (got {v_rms!r})")
    if not (isinstance(n, (int, float, np.floating)) and math.isfinite(n) and n >= 1.0):
        raise InputError(f"ac_bias N must be a finite number >= 1 (1 = pure sine; got {n!r})")


def ac_bias_signals(t: ArrayLike, v_rms: float, n: float = 1.0, frequency_hz: float = 1.0,
                    phase: float = 0.0) -> tuple[Array, Array]:
    """Waveforms S1(t), S2(t) of the ac-bias circuit (paper Fig. 22).

    Parameters
    ----------
    t : array_like
        Time [s].
    v_rms : float
        Rms of the input sine S [V].
    n : float
        Amplification N of the half cycle along the polarization (1 = pure sine, S1 = S2 = S).
    frequency_hz : float
        Drive frequency [Hz].
    phase : float
        Phase of S = A sin(2 pi f t + phase) [rad].

    Returns
    -------
    s1, s2 : ndarray
        Voltages on the top-side (S1) and bottom-side (S2) sheets [V].
    """
    _check_drive(v_rms, n)
    amp = math.sqrt(2.0) * v_rms
    s = np.sin(2.0 * np.pi * frequency_hz * np.asarray(t, dtype=float) + phase)
    s1 = amp * (s + (n - 1.0) * np.maximum(s, 0.0))
    s2 = amp * (s + (n - 1.0) * np.minimum(s, 0.0))
    return s1, s2


def ac_bias_harmonics(v_rms: float, n: float = 1.0, k_max: int = 8) -> Array:
    """Complex Fourier coefficients of S1 and S2.

    ``S_j(theta) = Re sum_k c[j, k] exp(i k theta)`` with ``theta = omega t + phase`` and
    ``S = A sin(theta)``.  From the half-wave rectified sine
    ``max(sin t, 0) = 1/pi + sin(t)/2 - (2/pi) sum_{k even} cos(k t)/(k^2 - 1)``:

    - ``c[:, 1] = -i A (N + 1)/2`` for both signals (the fundamental),
    - ``c[0, 0] = (N - 1) A / pi``, ``c[1, 0] = -(N - 1) A / pi`` (opposite means),
    - even k >= 2: ``c[0, k] = -2 (N - 1) A / (pi (k^2 - 1))``, ``c[1, k] = -c[0, k]``,
    - odd k >= 3: 0.

    Parameters
    ----------
    v_rms : float
        Rms of the input sine [V].
    n : float
        Ac-bias amplification N (>= 1).
    k_max : int
        Highest harmonic returned.

    Returns
    -------
    ndarray, complex, shape (2, k_max + 1)
        Rows S1, S2; column k is harmonic k [V] (column 0 the mean, real).
    """
    _check_drive(v_rms, n)
    if int(k_max) != k_max or k_max < 1:
        raise InputError(f"k_max must be a whole number >= 1 (got {k_max!r})")
    amp = math.sqrt(2.0) * v_rms
    c = np.zeros((2, int(k_max) + 1), dtype=complex)
    c[:, 1] = -1j * amp * (n + 1.0) / 2.0
    c[0, 0] = (n - 1.0) * amp / math.pi
    c[1, 0] = -c[0, 0]
    for k in range(2, int(k_max) + 1, 2):
        c[0, k] = -2.0 * (n - 1.0) * amp / (math.pi * (k * k - 1.0))
        c[1, k] = -c[0, k]
    return c


def ac_bias_gain(n: float) -> float:
    """Fundamental induced moment of a symmetric bender, ac bias against pure sine, same input rms.

    ``(N + 1) / 2``: 1 for a pure sine, 2 for the paper's 3:1 circuit.
    """
    _check_drive(0.0, n)
    return (n + 1.0) / 2.0


def signal_extremes(v_rms: float, n: float = 1.0) -> Array:
    """Minimum and maximum of S1 and S2 over a cycle [V].

    Returns
    -------
    ndarray, shape (2, 2)
        ``[[min S1, max S1], [min S2, max S2]] = [[-A, N A], [-N A, A]]``.
    """
    _check_drive(v_rms, n)
    amp = math.sqrt(2.0) * v_rms
    return np.array([[-amp, n * amp], [-n * amp, amp]])


def peak_field_against_polarization(v_rms: float, n: float, thickness: ArrayLike,
                                    side: ArrayLike, signal: ArrayLike) -> Array:
    """Largest field against the polarization in each piezo layer over a drive cycle.

    A top layer (``side = +1``) is driven against its polarization by a negative voltage, a bottom
    layer (``side = -1``) by a positive one.

    Parameters
    ----------
    v_rms, n : float
        Drive: input rms [V] and ac-bias amplification.
    thickness : array_like
        Layer thicknesses [m].
    side : array_like of {+1, -1}
        Side of the shim (+1 top, -1 bottom).
    signal : array_like of {0, 1}
        Drive signal of each layer (0 = S1, 1 = S2).

    Returns
    -------
    ndarray
        Peak field against the polarization [V/m], one per layer.
    """
    ext = signal_extremes(v_rms, n)
    t = np.asarray(thickness, dtype=float)
    sd = np.asarray(side)
    sg = np.asarray(signal, dtype=int)
    against = np.where(sd > 0, -ext[sg, 0], ext[sg, 1])
    return np.maximum(against, 0.0) / t


def check_depoling(v_rms: float, n: float, thickness: ArrayLike, side: ArrayLike,
                   signal: ArrayLike, depoling_field: ArrayLike) -> Array:
    """Refuse a drive that would depole a layer; return the peak fields if it is safe.

    Parameters
    ----------
    v_rms, n : float
        Drive: input rms [V] and ac-bias amplification N.
    thickness, side, signal : array_like
        Layers as in :func:`peak_field_against_polarization`.
    depoling_field : array_like
        Coercive (depoling) field of each layer's material [V/m] (paper sec. V.C: 140 V on a
        7.5-mil PZT-5H sheet).

    Returns
    -------
    ndarray
        Peak field against the polarization of each layer [V/m].

    Raises
    ------
    InputError
        If any layer's peak field against its polarization exceeds its depoling field.
    """
    field = peak_field_against_polarization(v_rms, n, thickness, side, signal)
    limit = np.asarray(depoling_field, dtype=float) * np.ones_like(field)
    bad = np.nonzero(field > limit * (1.0 + 1e-12))[0]
    if bad.size:
        i = int(bad[np.argmax(field[bad] / limit[bad])])
        t = float(np.asarray(thickness, dtype=float).reshape(-1)[i]
                  if np.ndim(thickness) else thickness)
        # the field is linear in the drive: the largest voltage from the field of 1 V rms (the
        # ratio of the fields would be inf / inf for a drive whose field overflows)
        per_volt = peak_field_against_polarization(1.0, n, thickness, side, signal)
        raise InputError(
            f"drive {v_rms:g} V rms (ac bias {n:g}:1) would depole layer {i}: peak field against "
            f"the polarization {field[i] * METRE_PER_MIL:.3g} V/mil ({field[i] * t:.4g} V on "
            f"{t / METRE_PER_MIL:.3g} mil) exceeds the depoling limit "
            f"{limit[i] * METRE_PER_MIL:.3g} V/mil "
            f"({limit[i] * t:.4g} V); lower voltage_rms to at most "
            f"{limit[i] / per_volt[i]:.4g} V rms")
    return field
