"""Theodorsen's flap constants and his exact incompressible loads on an oscillating flapped airfoil.

This module is the *reference* the indicial model (:mod:`smartrotor.physics.aero.indicial`) is
tested against; the indicial model never calls :func:`harmonic_loads`.

Conventions (Theodorsen, NACA Report 496, 1935): chordwise coordinate in semichords ``b`` from
mid-chord (leading edge -1, trailing edge +1); hinge at ``e`` (Theodorsen's ``c``), ``e = 1 - 2E``
for a flap of ``E`` chords; pitch axis at ``a``. Plunge ``h`` positive down, pitch ``alpha``
positive nose up, flap ``delta`` positive trailing edge down. Lift positive up, pitching moment
positive nose up, hinge moment positive in the sense of ``delta``.

Coefficients: lift per ``0.5 rho V^2 c`` (= ``rho V^2 b``), moments per ``0.5 rho V^2 c^2``
(= ``2 rho V^2 b^2``), all per unit span.

References
----------
Theodorsen, T., "General theory of aerodynamic instability and the mechanism of flutter",
NACA Report 496, 1935.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import hankel2, jv

from smartrotor.errors import InputError

__all__ = [
    "FlapConstants",
    "HarmonicLoads",
    "flap_constants",
    "hinge_position",
    "theodorsen_function",
    "loewy_function",
    "harmonic_loads",
    "flap_loads",
]


def hinge_position(flap_chord_ratio: float) -> float:
    """Hinge position ``e = 1 - 2E`` [semichords aft of mid-chord].

    Parameters
    ----------
    flap_chord_ratio : float
        Flap chord over airfoil chord ``E`` [-], in (0, 1).

    Returns
    -------
    float
        Hinge position ``e`` [semichords].
    """
    E = float(flap_chord_ratio)
    if not np.isfinite(E) or not 0.0 < E < 1.0:
        raise InputError(f"flap_chord_ratio must lie in (0, 1), got {flap_chord_ratio!r}")
    return 1.0 - 2.0 * E


@dataclass(frozen=True)
class FlapConstants:
    """Theodorsen's geometric constants F1..F14 for hinge ``e`` and pitch axis ``a``.

    All are dimensionless; ``e`` and ``a`` are in semichords aft of mid-chord.
    """

    e: float
    a: float
    F1: float
    F2: float
    F3: float
    F4: float
    F5: float
    F6: float
    F7: float
    F8: float
    F9: float
    F10: float
    F11: float
    F12: float
    F13: float
    F14: float


def flap_constants(e: float, a: float = 0.0) -> FlapConstants:
    """Theodorsen's constants T1..T14 (Leishman's F1..F14), NACA Report 496.

    Parameters
    ----------
    e : float
        Hinge position [semichords aft of mid-chord], in (-1, 1).
    a : float, optional
        Pitch axis [semichords aft of mid-chord]; only F9, F13, F14 depend on it.

    Returns
    -------
    FlapConstants
    """
    e = float(e)
    a = float(a)
    if not np.isfinite(e) or not -1.0 < e < 1.0:
        raise InputError(f"hinge position e must lie in (-1, 1) semichords, got {e!r}")
    if not np.isfinite(a):
        raise InputError(f"pitch axis a must be finite, got {a!r}")
    s = np.sqrt(1.0 - e * e)
    phi = np.arccos(e)
    F1 = -(2.0 + e * e) * s / 3.0 + e * phi
    F2 = e * (1.0 - e * e) - s * (1.0 + e * e) * phi + e * phi * phi
    F3 = (
        -(0.125 + e * e) * phi * phi
        + 0.25 * e * s * (7.0 + 2.0 * e * e) * phi
        - 0.125 * (1.0 - e * e) * (5.0 * e * e + 4.0)
    )
    F4 = -phi + e * s
    F5 = -(1.0 - e * e) - phi * phi + 2.0 * e * s * phi
    F7 = -(0.125 + e * e) * phi + 0.125 * e * s * (7.0 + 2.0 * e * e)
    F8 = -s * (1.0 + 2.0 * e * e) / 3.0 + e * phi
    F9 = 0.5 * (s**3 / 3.0 + a * F4)
    F10 = s + phi
    F11 = (1.0 - 2.0 * e) * phi + (2.0 - e) * s
    F12 = (2.0 + e) * s - (1.0 + 2.0 * e) * phi
    F13 = -0.5 * (F7 + (e - a) * F1)
    F14 = 1.0 / 16.0 + a * e / 2.0
    return FlapConstants(
        e=e, a=a, F1=F1, F2=F2, F3=F3, F4=F4, F5=F5, F6=F2, F7=F7, F8=F8, F9=F9,
        F10=F10, F11=F11, F12=F12, F13=F13, F14=F14,
    )  # fmt: skip


def theodorsen_function(k: ArrayLike) -> np.ndarray:
    """Theodorsen's lift deficiency function C(k) = H1(k) / (H1(k) + i H0(k)), H = Hankel 2nd kind.

    Parameters
    ----------
    k : array_like
        Reduced frequency ``k = omega b / V`` [-], >= 0. ``C(0) = 1``.

    Returns
    -------
    numpy.ndarray
        Complex C(k).
    """
    k = np.asarray(k, dtype=float)
    if np.any(~np.isfinite(k)) or np.any(k < 0):
        raise InputError("reduced frequency k must be finite and >= 0")
    out = np.ones(k.shape, dtype=complex)
    pos = k > 0
    h1 = hankel2(1, k[pos])
    h0 = hankel2(0, k[pos])
    out[pos] = h1 / (h1 + 1j * h0)
    return out


def loewy_function(k: ArrayLike, frequency_ratio: float, spacing: ArrayLike) -> np.ndarray:
    r"""Loewy's lift deficiency function of a hovering blade with its returning wake.

    A blade oscillating at ``omega`` in hover lays its shed wake in layers below the rotor, one
    per revolution, ``h`` semichords apart (``h = 2 pi lambda R / b`` for the wake of one active
    blade, ``lambda`` the inflow ratio); the layers return under the blade with the phase
    ``2 pi m`` of the frequency ratio ``m = omega / Omega``.  For one blade (Loewy 1957, eq. 24;
    Johnson, *Helicopter Theory*, 1980, sec. 10.6.3, with ``Q = 1``)::

        C'(k) = (H1 + 2 J1 W) / (H1 + i H0 + 2 (J1 + i J0) W),
        W = 1 / (exp(k h) exp(2 pi i m) - 1),

    with the Hankel functions ``H_n = H_n^(2)(k)`` of the e^{i omega t} convention of
    :func:`theodorsen_function`, to which it reduces as ``h -> inf``.  At an integer frequency
    ratio the layers return in phase and the deficiency is strongest: as ``h -> 0``,
    ``C' -> J1 / (J1 + i J0)``.

    Parameters
    ----------
    k : array_like
        Reduced frequency ``omega b / V`` [-], >= 0 (``C'(0) = 1``).
    frequency_ratio : float
        ``m = omega / Omega`` [-] (n for an n/rev excitation).
    spacing : array_like
        Wake layer spacing ``h`` [semichords], >= 0, broadcast with ``k`` (0: the layers in the
        blade's plane, e.g. at zero thrust; at an integer ``m`` the limit above).

    Returns
    -------
    numpy.ndarray
        Complex C'(k).

    References
    ----------
    Loewy, R. G., "A two-dimensional approximation to the unsteady aerodynamics of rotary
    wings", J. Aeronaut. Sci. 24(2), 1957, 81-92.
    """
    k, h = np.broadcast_arrays(np.asarray(k, dtype=float), np.asarray(spacing, dtype=float))
    m = float(frequency_ratio)
    if np.any(~np.isfinite(k)) or np.any(k < 0):
        raise InputError("reduced frequency k must be finite and >= 0")
    if np.any(~(h >= 0)) or not np.isfinite(m):
        raise InputError("the wake spacing must be >= 0 and the frequency ratio finite")
    out = np.ones(k.shape, dtype=complex)
    pos = k > 0
    kp, hp = k[pos], h[pos]
    h1, h0 = hankel2(1, kp), hankel2(0, kp)
    j1, j0 = jv(1, kp), jv(0, kp)
    q = np.exp(-kp * hp - 2j * np.pi * m)                # W = q / (1 - q): 0 for a far wake
    gap = 1.0 - q
    coincident = np.abs(gap) < 1e-12                    # W infinite: the in-phase limit
    w = q / np.where(coincident, 1.0, gap)
    out[pos] = np.where(coincident, j1 / (j1 + 1j * j0),
                        (h1 + 2.0 * j1 * w) / (h1 + 1j * h0 + 2.0 * (j1 + 1j * j0) * w))
    return out


@dataclass(frozen=True)
class HarmonicLoads:
    """Complex load coefficients of a harmonic motion (amplitudes of ``Re(x e^{i omega t})``).

    Attributes
    ----------
    lift : complex or numpy.ndarray
        c_l per ``0.5 rho V^2 c``, positive up.
    moment : complex or numpy.ndarray
        c_m about the pitch axis ``a`` per ``0.5 rho V^2 c^2``, positive nose up.
    hinge : complex or numpy.ndarray
        c_h per ``0.5 rho V^2 c^2``, positive in the sense of ``delta``.
    """

    lift: complex | np.ndarray
    moment: complex | np.ndarray
    hinge: complex | np.ndarray


def harmonic_loads(
    k: ArrayLike,
    flap_chord_ratio: float,
    axis: float = -0.5,
    alpha: complex = 0.0,
    plunge: complex = 0.0,
    delta: complex = 0.0,
) -> HarmonicLoads:
    """Theodorsen's exact incompressible loads for harmonic pitch, plunge and flap motion.

    Motion ``x(t) = Re(x0 e^{i omega t})`` with ``k = omega b / V``. Lift, moment about ``a`` and
    hinge moment are NACA Report 496's P, M_alpha and T_beta (lift taken positive up), made
    dimensionless.

    Parameters
    ----------
    k : array_like
        Reduced frequency [-], >= 0.
    flap_chord_ratio : float
        Flap chord / chord ``E`` [-].
    axis : float, optional
        Pitch (and moment reference) axis ``a`` [semichords aft of mid-chord]; -0.5 = quarter
        chord.
    alpha : complex, optional
        Pitch amplitude [rad], positive nose up.
    plunge : complex, optional
        Plunge amplitude ``h/b`` [-] (semichords), positive down.
    delta : complex, optional
        Flap amplitude [rad], positive trailing edge down.

    Returns
    -------
    HarmonicLoads
    """
    e = hinge_position(flap_chord_ratio)
    F = flap_constants(e, axis)
    a = float(axis)
    k = np.asarray(k, dtype=float)
    C = theodorsen_function(k)
    ik = 1j * k
    k2 = k * k
    # Q / V: downwash at the three-quarter chord (Theodorsen's Q) over V
    q_over_v = (
        alpha + ik * plunge + (0.5 - a) * ik * alpha + F.F10 / np.pi * delta
        + F.F11 / (2.0 * np.pi) * ik * delta
    )  # fmt: skip
    lift = (
        np.pi * (-k2 * plunge + ik * alpha + a * k2 * alpha)
        + (-F.F4 * ik + F.F1 * k2) * delta
        + 2.0 * np.pi * C * q_over_v
    )
    moment = (
        0.5 * np.pi * (-a * k2 * plunge - (0.5 - a) * ik * alpha + (0.125 + a * a) * k2 * alpha)
        - 0.5
        * (
            (F.F4 + F.F10)
            + (F.F1 - F.F8 - (e - a) * F.F4 + 0.5 * F.F11) * ik
            + (F.F7 + (e - a) * F.F1) * k2
        )
        * delta
        + np.pi * (a + 0.5) * C * q_over_v
    )
    hinge = (
        -0.5 * F.F1 * k2 * plunge
        + 0.5 * (2.0 * F.F9 + F.F1 - (a - 0.5) * F.F4) * ik * alpha
        + F.F13 * k2 * alpha
        + (
            -(F.F5 - F.F4 * F.F10) / (2.0 * np.pi)
            + F.F4 * F.F11 / (4.0 * np.pi) * ik
            - F.F3 / (2.0 * np.pi) * k2
        )
        * delta
        - 0.5 * F.F12 * C * q_over_v
    )
    if k.ndim == 0:
        return HarmonicLoads(complex(lift), complex(moment), complex(hinge))
    return HarmonicLoads(lift, moment, hinge)


def flap_loads(k: ArrayLike, flap_chord_ratio: float, axis: float = -0.5) -> HarmonicLoads:
    """Theodorsen's exact loads per radian of harmonic flap motion (no pitch, no plunge).

    Parameters
    ----------
    k : array_like
        Reduced frequency ``omega b / V`` [-].
    flap_chord_ratio : float
        Flap chord / chord [-].
    axis : float, optional
        Moment reference axis [semichords aft of mid-chord]; default quarter chord.

    Returns
    -------
    HarmonicLoads
        Complex c_l, c_m (about ``axis``), c_h per radian of flap amplitude.
    """
    return harmonic_loads(k, flap_chord_ratio, axis=axis, delta=1.0)
