"""The periodic system both solvers work on.

Second-order structural degrees of freedom ``q`` (n) coupled to first-order states ``x`` (m), e.g.
the unsteady-aerodynamic states of the flap section:

    M q'' + C q' + K q = f(t) + G x + N(q')
    x' = A x + Bq q + Bv q' + e(t)

``N(q') = - sum_k s_k h_k sgn_k(s_k . q')`` is friction acting on the coordinates ``s_k . q`` (the
flap angle) with moment magnitude ``h_k`` (paper eq. 27).  The terms come from the model (the
hinge's Coulomb law, :class:`smartrotor.physics.hinge.CoulombFriction`) through the
:class:`FrictionTerm` interface: each supplies its regularised sign law and its slope for a width
``eps`` the solver chooses; both solvers use the same width so they solve the same equations.
The sign law must depend on the rate through ``rate / width`` (as ``tanh(rate / width)``): the
FET sensitivity to the friction magnitude takes the width derivative from the slope.
The forcing is periodic with period ``T``: in hover and in the vacuum chamber the system is
time-invariant, so the period is that of the excitation, a whole harmonic of the rotor speed or not.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from smartrotor.errors import InputError

Array = NDArray[np.float64]
Forcing = Callable[[Array], Array]


class FrictionTerm(Protocol):
    """A friction term the solvers consume: ``-s h sgn(s . q')``, ``sgn`` regularised.

    Attributes
    ----------
    selector : ndarray, shape (n,)
        Row giving the rubbing coordinate from ``q``.
    magnitude : float
        Force/moment magnitude ``h`` in the units of the generalised force of ``s . q``.

    Notes
    -----
    A term may also define ``rate_of_sign(sign, width)``, the inverse of :meth:`sign` on
    ``|sign| < 1``; the FET solver then starts each finer mesh of a refinement with a Newton step
    written in that form where the coarser mesh's joint holds (see
    :func:`smartrotor.physics.solve.friction._predict_moments`).
    """

    selector: Array
    magnitude: float

    def sign(self, rate: Array, width: float) -> Array:
        """Regularised sign of the rubbing rate for the width ``width`` (same units)."""

    def sign_slope(self, rate: Array, width: float) -> Array:
        """Return the derivative of :meth:`sign` with respect to the rate."""

    def with_magnitude(self, magnitude: float) -> FrictionTerm:
        """Return the same term with another magnitude."""


@dataclass(frozen=True)
class SeparableForcing:
    """A forcing made of scalar signals times fixed load vectors: ``f(t) = S(t) @ loads``.

    The FET load vector of such a forcing is formed from the signals' element integrals
    (``n_signals`` columns) instead of the ``n`` columns of the forcing; called, it is the
    forcing itself.

    Attributes
    ----------
    signals : callable
        ``S(t)``: times (k,) -> (k, n_signals), e.g. the two sheet voltages of the bender [V].
    loads : ndarray, shape (n_signals, n)
        Generalised force per unit of each signal (e.g. [N m/V] on the flap DOF).
    signals_key : hashable, optional
        A value that identifies the signals: two forcings whose keys are equal (and not None)
        have the same signals (e.g. ``("ac-bias", N, f)``; the amplitude is not part of it).
        With it a solver may reuse the load vector and response it formed for the same signals
        and loads at another amplitude (:meth:`shape_key`); None: never reused.
    amplitude : float
        Scale of the signals: the forcing is ``amplitude * S(t) @ loads`` (e.g. the peak drive
        voltage with signals of unit amplitude), so that drives differing only in amplitude
        share their unit load vector (the response is linear in it).
    """

    signals: Callable[[Array], Array]
    loads: Array
    signals_key: Hashable | None = None
    amplitude: float = 1.0

    def __call__(self, t: Array) -> Array:
        """Return the forcing at times ``t`` (k,) as a (k, n) array."""
        return self.amplitude * (self.signals(t) @ self.loads)

    def shape_key(self) -> tuple | None:
        """Return a value equal for forcings of equal signals and loads at any amplitude."""
        if self.signals_key is None:
            return None
        loads = np.asarray(self.loads, dtype=float)
        return (self.signals_key, loads.shape, loads.tobytes())


@dataclass(frozen=True)
class PeriodicSystem:
    """Linear periodic system with optional first-order states and Coulomb friction.

    Attributes
    ----------
    M, C, K : ndarray, shape (n, n)
        Mass, damping and stiffness of the second-order DOFs.
    forcing : callable
        ``f(t)`` for an array of times (k,) returning (k, n) generalised forces (a
        :class:`SeparableForcing` if it is signals times fixed loads).
    period : float
        Period T of the forcing [s].
    A, Bq, Bv : ndarray, shapes (m, m), (m, n), (m, n)
        First-order state equations ``x' = A x + Bq q + Bv q' + e(t)``.
    G : ndarray, shape (n, m)
        Force of the states on the DOFs.
    state_forcing : callable, optional
        ``e(t)``: (k,) -> (k, m).
    friction : tuple of FrictionTerm
        Friction terms (e.g. the hinge's :class:`smartrotor.physics.hinge.CoulombFriction`).
    """

    M: Array
    C: Array
    K: Array
    forcing: Forcing
    period: float
    A: Array = field(default_factory=lambda: np.zeros((0, 0)))
    Bq: Array | None = None
    Bv: Array | None = None
    G: Array | None = None
    state_forcing: Forcing | None = None
    friction: tuple[FrictionTerm, ...] = ()

    def __post_init__(self) -> None:
        n = self.M.shape[0]
        m = self.A.shape[0]
        for name in ("M", "C", "K"):
            if getattr(self, name).shape != (n, n):
                raise InputError(f"{name} must be {n}x{n}")
        if not (np.isfinite(self.period) and self.period > 0):
            raise InputError(f"period must be > 0, got {self.period}")
        zeros = {"Bq": (m, n), "Bv": (m, n), "G": (n, m)}
        for name, shape in zeros.items():
            value = getattr(self, name)
            if value is None:
                object.__setattr__(self, name, np.zeros(shape))
            elif value.shape != shape:
                raise InputError(f"{name} must have shape {shape}, got {value.shape}")

    @property
    def n(self) -> int:
        """Number of second-order DOFs."""
        return self.M.shape[0]

    @property
    def m(self) -> int:
        """Number of first-order states."""
        return self.A.shape[0]

    def force(self, t: Array) -> Array:
        """Generalised forcing at times ``t`` as a (k, n) array."""
        return np.asarray(self.forcing(np.asarray(t, dtype=float)), dtype=float).reshape(
            len(t), self.n)

    def state_force(self, t: Array) -> Array:
        """State forcing at times ``t`` as a (k, m) array."""
        if self.state_forcing is None:
            return np.zeros((len(t), self.m))
        return np.asarray(self.state_forcing(np.asarray(t, dtype=float)),
                          dtype=float).reshape(len(t), self.m)


def state_matrix(system: PeriodicSystem) -> Array:
    """First-order form ``z' = A z`` of the unforced linear system, ``z = [q, q', x]``.

    Friction is left out (it is not linear); used by the eigen-analysis of the coupled system
    and the ring-downs of the virtual rig.
    """
    n, m = system.n, system.m
    minv = np.linalg.inv(system.M)
    a = np.zeros((2 * n + m, 2 * n + m))
    a[:n, n:2 * n] = np.eye(n)
    a[n:2 * n, :n] = -minv @ system.K
    a[n:2 * n, n:2 * n] = -minv @ system.C
    if m:
        a[n:2 * n, 2 * n:] = minv @ system.G
        a[2 * n:, :n] = system.Bq
        a[2 * n:, n:2 * n] = system.Bv
        a[2 * n:, 2 * n:] = system.A
    return a
