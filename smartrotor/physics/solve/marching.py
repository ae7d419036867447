"""Time-marching reference for the periodic response (scipy ``solve_ivp``).

Integrates the same equations as :mod:`smartrotor.physics.solve.fet` (see
:mod:`smartrotor.physics.solve.system`) in first-order form ``z = [q, q', x]`` from rest, period
after period, until the state at the start of a period repeats to a relative tolerance; the last
period is the periodic response.  Much slower than FET; used to verify it and by the virtual test
rig.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from smartrotor.physics.solve.system import PeriodicSystem

Array = NDArray[np.float64]


@dataclass(frozen=True)
class MarchingSolution:
    """Last period of a time-marching solution.

    Attributes
    ----------
    t : ndarray, shape (k,)
        Sample times in [0, T) (uniform, k samples).
    q, qdot : ndarray, shape (k, n)
    x : ndarray, shape (k, m)
    periods : int
        Periods integrated.
    converged : bool
        Periodicity reached within ``max_periods``.
    """

    t: Array
    q: Array
    qdot: Array
    x: Array
    period: float
    periods: int
    converged: bool

    def harmonic(self, values: str = "q", k: int = 1) -> Array:
        """Complex Fourier coefficient of harmonic ``k`` (same convention as FET)."""
        data = {"q": self.q, "qdot": self.qdot, "x": self.x}[values]
        phase = np.exp(-2j * np.pi * k * self.t / self.period)
        scale = 2.0 if k else 1.0
        return scale * np.mean(phase[:, None] * data, axis=0)


def solve_marching(system: PeriodicSystem, friction_eps: Array | None = None,
                   rtol: float = 1e-9, atol: float = 1e-12, periodic_tol: float = 1e-7,
                   max_periods: int = 400, samples: int = 512,
                   method: str = "Radau", initial_state: Array | None = None) -> MarchingSolution:
    """Integrate ``system`` from rest to its periodic steady state.

    Parameters
    ----------
    system : PeriodicSystem
    friction_eps : ndarray, optional
        Regularisation widths of ``sgn`` (use the FET solution's ``friction_eps`` to solve the
        same equations).  Required if the system has friction.
    rtol, atol : float
        Integrator tolerances.
    periodic_tol : float
        Relative change of the state over one period that counts as periodic.
    max_periods : int
        Give up after this many periods (``converged`` False, with a warning).
    samples : int
        Uniform samples of the last period.
    method : str
        ``solve_ivp`` method (implicit ``Radau`` handles the stiff bender modes).
    initial_state : ndarray, shape (2n + m,), optional
        State ``[q, q', x]`` at t = 0 to start from (default: rest).  Starting from another
        solver's periodic solution tests whether that solution is an attracting steady state.
    """
    from scipy.integrate import solve_ivp  # here: a FET prediction need not import it

    n, m = system.n, system.m
    if system.friction and friction_eps is None:
        raise ValueError("friction_eps is required for a system with friction")
    eps = np.asarray(friction_eps if friction_eps is not None else [], dtype=float)
    minv = sla.inv(system.M)
    size = 2 * n + m
    lin = np.zeros((size, size))
    lin[:n, n:2 * n] = np.eye(n)
    lin[n:2 * n, :n] = -minv @ system.K
    lin[n:2 * n, n:2 * n] = -minv @ system.C
    if m:
        lin[n:2 * n, 2 * n:] = minv @ system.G
    lin[2 * n:, :n] = system.Bq
    lin[2 * n:, n:2 * n] = system.Bv
    lin[2 * n:, 2 * n:] = system.A
    # the friction terms on the first-order form: the rate v = s . q' of each term, the force
    # -|h| sgn_eps(v) s, premultiplied by M^-1 (the rhs is called ~10^4 times per period)
    rubbing = [(np.asarray(fr.selector, dtype=float), minv @ np.asarray(fr.selector, dtype=float),
                fr, float(e)) for fr, e in zip(system.friction, eps, strict=True)]
    outer = [np.outer(ms, s) for s, ms, _, _ in rubbing]
    has_states = bool(m) and system.state_forcing is not None

    def rhs(t: float, z: Array) -> Array:
        dz = lin @ z
        tt = np.array([t])
        dz[n:2 * n] += minv @ system.force(tt)[0]
        if has_states:
            dz[2 * n:] += system.state_force(tt)[0]
        qdot = z[n:2 * n]
        for s, ms, fr, e in rubbing:
            dz[n:2 * n] -= (fr.magnitude * fr.sign(np.array([qdot @ s]), e)[0]) * ms
        return dz

    def jac(t: float, z: Array) -> Array:
        if not rubbing:
            return lin
        out = lin.copy()
        qdot = z[n:2 * n]
        for (s, _, fr, e), o in zip(rubbing, outer, strict=True):
            out[n:2 * n, n:2 * n] -= (fr.magnitude
                                     * fr.sign_slope(np.array([qdot @ s]), e)[0]) * o
        return out

    period = system.period
    z = np.zeros(size) if initial_state is None else np.array(initial_state, dtype=float)
    if z.shape != (size,):
        raise ValueError(f"initial_state must have shape ({size},), got {z.shape}")
    converged = False
    diverging = False
    periods = 0
    first_norm = None
    while periods < max_periods:
        periods += 1
        sol = solve_ivp(rhs, (0.0, period), z, method=method, jac=jac, rtol=rtol, atol=atol,
                        dense_output=True)
        z_end = sol.y[:, -1]
        norm = np.linalg.norm(z_end)
        change = np.linalg.norm(z_end - z) / max(norm, 1e-300)
        z = z_end
        if change < periodic_tol:
            converged = True
            break
        first_norm = norm if first_norm is None else first_norm
        if not np.isfinite(norm) or norm > 1e4 * max(first_norm, 1e-300):
            diverging = True
            break
    if diverging:
        warnings.warn(f"time marching diverges after {periods} periods (the response grows "
                      "10^4-fold): the system is unstable and has no periodic steady state",
                      RuntimeWarning, stacklevel=2)
    elif not converged:
        warnings.warn(f"time marching not periodic after {max_periods} periods",
                      RuntimeWarning, stacklevel=2)
    t = np.arange(samples) * period / samples
    zz = sol.sol(t).T
    return MarchingSolution(t, zz[:, :n], zz[:, n:2 * n], zz[:, 2 * n:], period, periods,
                            converged)
