"""Periodic response by finite elements in time (paper sec. III.D.3; Borri 1986; Panda & Chopra).

The period T is divided into ``n_elements`` equal time elements, each with Lagrange polynomials of
``order`` p on p + 1 equally spaced nodes (the paper: 8 elements, 5th order).  Neighbouring
elements share their end nodes (C0 continuity) and the last node is the first one (periodicity),
leaving ``n_elements * p`` time nodes per degree of freedom.

Weak form of ``M q'' + C q' + K q = f + G x + N(q')`` (the boundary term of the integration by parts
cancels by periodicity) and Galerkin form of ``x' = A x + Bq q + Bv q' + e``:

    int_0^T [ -dq'^T M q' + dq^T (C q' + K q - G x - f - N) ] dt = 0
    int_0^T   dx^T (x' - A x - Bq q - Bv q' - e) dt = 0

With ``L``, ``L'`` the global time basis, ``Mt = int L L``, ``Dt = int L L'``, ``St = int L' L'``
(sparse, N x N) the linear part is a Kronecker sum

    J = St (x) [[-M, 0], [0, 0]] + Dt (x) [[C, 0], [-Bv, I]] + Mt (x) [[K, -G], [-Bq, -A]]

solved with a sparse LU.  Coulomb friction is solved as the nonlinearity it is: Newton iterations on
the whole periodic solution, started from the describing-function (equivalent viscous) solution,
with continuation on the regularisation width of ``sgn``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from smartrotor.errors import InputError
from smartrotor.solve.system import PeriodicSystem, friction_force

Array = NDArray[np.float64]


@lru_cache(maxsize=16)
def _reference_element(order: int, n_gauss: int) -> tuple[Array, Array, Array, Array]:
    """Lagrange basis on equispaced nodes of [0, 1] at Gauss points.

    Returns
    -------
    xi, w : Gauss points and weights on [0, 1]
    L, dL : (n_gauss, order + 1) basis values and d/dxi
    """
    nodes = np.linspace(0.0, 1.0, order + 1)
    x, w = np.polynomial.legendre.leggauss(n_gauss)
    xi, w = 0.5 * (x + 1.0), 0.5 * w
    L = np.ones((n_gauss, order + 1))
    dL = np.zeros((n_gauss, order + 1))
    for a in range(order + 1):
        others = [b for b in range(order + 1) if b != a]
        denom = np.prod([nodes[a] - nodes[b] for b in others])
        for b in others:
            L[:, a] *= (xi - nodes[b])
        L[:, a] /= denom
        for c in others:
            term = np.ones_like(xi)
            for b in others:
                if b != c:
                    term *= (xi - nodes[b])
            dL[:, a] += term / denom
    return xi, w, L, dL


@dataclass(frozen=True)
class TimeMesh:
    """Global time mesh of the periodic FET discretisation."""

    period: float
    n_elements: int
    order: int
    n_gauss: int

    @property
    def n_nodes(self) -> int:
        """Number of distinct time nodes (periodic)."""
        return self.n_elements * self.order

    @property
    def h(self) -> float:
        """Element duration [s]."""
        return self.period / self.n_elements

    def node_times(self) -> Array:
        """Return the times of the global nodes in [0, T)."""
        return np.arange(self.n_nodes) * self.h / self.order

    def connectivity(self) -> Array:
        """(n_elements, order + 1) global node index of each element node."""
        e = np.arange(self.n_elements)[:, None] * self.order + np.arange(self.order + 1)[None, :]
        return e % self.n_nodes

    def quadrature(self) -> tuple[Array, Array, Array, Array]:
        """Return Gauss times (n_el, n_g), weights [s], basis L and dL/dt [1/s]."""
        xi, w, L, dL = _reference_element(self.order, self.n_gauss)
        t = (np.arange(self.n_elements)[:, None] + xi[None, :]) * self.h
        return t, w * self.h, L, dL / self.h

    @property
    def scalar_matrices(self) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        """Global ``Mt = int L L``, ``Dt = int L L'``, ``St = int L' L'`` (sparse)."""
        return _scalar_matrices(self.period, self.n_elements, self.order, self.n_gauss)


@lru_cache(maxsize=32)
def _scalar_matrices(period: float, n_el: int, order: int, n_gauss: int):
    mesh = TimeMesh(period, n_el, order, n_gauss)
    _, w, L, dL = mesh.quadrature()
    me = np.einsum("g,ga,gb->ab", w, L, L)
    de = np.einsum("g,ga,gb->ab", w, L, dL)
    se = np.einsum("g,ga,gb->ab", w, dL, dL)
    conn = mesh.connectivity()
    rows = np.repeat(conn, order + 1, axis=1).ravel()
    cols = np.tile(conn, (1, order + 1)).ravel()
    shape = (mesh.n_nodes, mesh.n_nodes)
    out = []
    for block in (me, de, se):
        data = np.tile(block.ravel(), n_el)
        out.append(sp.csr_matrix((data, (rows, cols)), shape=shape))
    return tuple(out)


@dataclass(frozen=True)
class PeriodicSolution:
    """Periodic response on the FET time mesh.

    Attributes
    ----------
    mesh : TimeMesh
    q : ndarray, shape (N, n)
        DOFs at the time nodes.
    x : ndarray, shape (N, m)
        First-order states at the time nodes.
    converged : bool
    iterations : int
        Newton iterations (0 for a linear system).
    residual : float
        Final relative residual norm.
    friction_eps : ndarray
        Regularisation widths of ``sgn`` used for each friction term (rate units).
    """

    mesh: TimeMesh
    q: Array
    x: Array
    converged: bool
    iterations: int
    residual: float
    friction_eps: Array

    def evaluate(self, t: Array, derivative: int = 0) -> tuple[Array, Array]:
        """Interpolate ``q`` (or its first derivative) and ``x`` at arbitrary times ``t``."""
        mesh = self.mesh
        t = np.mod(np.asarray(t, dtype=float), mesh.period)
        e = np.minimum((t / mesh.h).astype(int), mesh.n_elements - 1)
        xi = t / mesh.h - e
        nodes = np.linspace(0.0, 1.0, mesh.order + 1)
        L = np.ones((len(t), mesh.order + 1))
        dL = np.zeros_like(L)
        for a in range(mesh.order + 1):
            others = [b for b in range(mesh.order + 1) if b != a]
            denom = np.prod([nodes[a] - nodes[b] for b in others])
            for b in others:
                L[:, a] *= xi - nodes[b]
            for c in others:
                term = np.ones_like(xi)
                for b in others:
                    if b != c:
                        term *= xi - nodes[b]
                dL[:, a] += term
            L[:, a] /= denom
            dL[:, a] /= denom * mesh.h
        conn = mesh.connectivity()[e]
        basis = L if derivative == 0 else dL
        q = np.einsum("ka,kan->kn", basis, self.q[conn])
        x = np.einsum("ka,kam->km", L, self.x[conn])
        return q, x

    def harmonic(self, values: str = "q", k: int = 1) -> Array:
        """Complex Fourier coefficient of harmonic ``k`` of the period, per DOF/state.

        ``y(t) ~ Re(c e^{i k 2 pi t / T})``, i.e. ``|c|`` is the amplitude (half peak-to-peak of a
        pure sinusoid) and ``angle(c)`` the phase of a cosine.  Computed by Gauss quadrature of
        the FET interpolant.
        """
        mesh = self.mesh
        t, w, L, _ = mesh.quadrature()
        conn = mesh.connectivity()
        data = self.q if values == "q" else self.x
        y = np.einsum("ga,eam->egm", L, data[conn])
        omega = 2 * np.pi * k / mesh.period
        phase = np.exp(-1j * omega * t)
        scale = (2.0 if k else 1.0) / mesh.period
        return scale * np.einsum("g,eg,egm->m", w, phase, y)


def _linear_operator(system: PeriodicSystem, mesh: TimeMesh, extra_c: Array | None = None):
    n, m = system.n, system.m
    mt, dt, st = mesh.scalar_matrices
    c = system.C if extra_c is None else system.C + extra_c
    s_sys = np.zeros((n + m, n + m))
    s_sys[:n, :n] = -system.M
    d_sys = np.zeros_like(s_sys)
    d_sys[:n, :n] = c
    d_sys[n:, :n] = -system.Bv
    d_sys[n:, n:] = np.eye(m)
    m_sys = np.zeros_like(s_sys)
    m_sys[:n, :n] = system.K
    m_sys[:n, n:] = -system.G
    m_sys[n:, :n] = -system.Bq
    m_sys[n:, n:] = -system.A
    return (sp.kron(st, s_sys) + sp.kron(dt, d_sys) + sp.kron(mt, m_sys)).tocsc()


def _load_vector(system: PeriodicSystem, mesh: TimeMesh) -> Array:
    n, m = system.n, system.m
    t, w, L, _ = mesh.quadrature()
    conn = mesh.connectivity()
    f = system.force(t.ravel()).reshape(mesh.n_elements, -1, n)
    b = np.zeros((mesh.n_nodes, n + m))
    np.add.at(b, (conn, slice(0, n)), np.einsum("g,ga,egn->ean", w, L, f))
    if m:
        e = system.state_force(t.ravel()).reshape(mesh.n_elements, -1, m)
        np.add.at(b, (conn, slice(n, n + m)), np.einsum("g,ga,egm->eam", w, L, e))
    return b.ravel()


def _friction_terms(system: PeriodicSystem, mesh: TimeMesh, y: Array, eps: Array):
    """Residual contribution ``+int L N`` (moved to the left: -(-N)) and its sparse Jacobian."""
    n, m = system.n, system.m
    nt = n + m
    _, w, L, dL = mesh.quadrature()
    conn = mesh.connectivity()
    q = y.reshape(mesh.n_nodes, nt)[:, :n]
    qdot = np.einsum("ga,ean->egn", dL, q[conn])
    ne, ng = qdot.shape[:2]
    force, jac = friction_force(system, qdot.reshape(-1, n), eps)
    force = force.reshape(ne, ng, n)
    jac = jac.reshape(ne, ng, n, n)
    r = np.zeros((mesh.n_nodes, nt))
    # the equation is ... - f - N = 0, so N enters the residual with a minus sign
    np.add.at(r, (conn, slice(0, n)), -np.einsum("g,ga,egn->ean", w, L, force))
    blocks = -np.einsum("g,ga,egij,gb->eaibj", w, L, jac, dL)  # (e, a, i, b, j)
    p1 = mesh.order + 1
    rows = (conn[:, :, None, None, None] * nt + np.arange(n)[None, None, :, None, None])
    cols = (conn[:, None, None, :, None] * nt + np.arange(n)[None, None, None, None, :])
    rows = np.broadcast_to(rows, (ne, p1, n, p1, n)).ravel()
    cols = np.broadcast_to(cols, (ne, p1, n, p1, n)).ravel()
    size = mesh.n_nodes * nt
    jmat = sp.csc_matrix((blocks.ravel(), (rows, cols)), shape=(size, size))
    return r.ravel(), jmat


def solve_fet(system: PeriodicSystem, n_elements: int = 8, order: int = 5,
              n_gauss: int | None = None, tol: float = 1e-10, max_iter: int = 60,
              eps_relative: float = 1e-3) -> PeriodicSolution:
    """Periodic response of ``system`` by finite elements in time.

    Parameters
    ----------
    system : PeriodicSystem
        The equations (see :mod:`smartrotor.solve.system`).
    n_elements : int
        Time elements per period (paper: 8).
    order : int
        Order of the Lagrange basis (paper: 5).
    n_gauss : int, optional
        Gauss points per element (default ``order + 5``, at least 10; friction is not polynomial).
    tol : float
        Relative residual of the Newton iterations.
    max_iter : int
        Newton iterations per continuation step.
    eps_relative : float
        Final regularisation width of ``sgn`` relative to the peak sliding rate of the
        describing-function solution.

    Returns
    -------
    PeriodicSolution
        ``converged`` is False (with a warning) if Newton did not reach ``tol``.
    """
    if n_elements < 1 or order < 1:
        raise InputError("n_elements and order must be >= 1")
    mesh = TimeMesh(system.period, n_elements, order, n_gauss or max(10, order + 5))
    n, m = system.n, system.m
    b = _load_vector(system, mesh)
    if not system.friction:
        y = spla.splu(_linear_operator(system, mesh)).solve(b)
        return _solution(mesh, y, n, m, True, 0, 0.0)

    omega = 2 * np.pi / system.period
    amp = _describing_function_amplitudes(system, mesh, b)
    y = spla.splu(_linear_operator(system, mesh, _equivalent_damping(system, omega, amp))).solve(b)
    rate = omega * amp
    j_lin = _linear_operator(system, mesh)
    norm_b = max(np.linalg.norm(b), 1e-300)
    iterations = 0
    converged = False
    res = np.inf
    for factor in (1e-1, 3e-2, 1e-2, 3e-3, eps_relative):
        if factor < eps_relative:
            continue
        eps = np.maximum(rate * factor, 1e-12)
        converged = False
        for _ in range(max_iter):
            r_nl, j_nl = _friction_terms(system, mesh, y, eps)
            r = j_lin @ y + r_nl - b
            res = np.linalg.norm(r) / norm_b
            if res < tol:
                converged = True
                break
            dy = spla.splu((j_lin + j_nl).tocsc()).solve(-r)
            # damped Newton: halve the step until the residual decreases
            step = 1.0
            for _ in range(20):
                y_try = y + step * dy
                r_try = j_lin @ y_try + _friction_terms(system, mesh, y_try, eps)[0] - b
                if np.linalg.norm(r_try) < np.linalg.norm(r) * (1 - 1e-4 * step):
                    break
                step *= 0.5
            y = y_try
            iterations += 1
        if factor == eps_relative:
            break
    if not converged:
        warnings.warn(f"FET Newton iterations did not converge (residual {res:.2e})",
                      RuntimeWarning, stacklevel=2)
    return _solution(mesh, y, n, m, converged, iterations, float(res), eps)


def _equivalent_damping(system: PeriodicSystem, omega: float, amp: Array) -> Array:
    """Return the describing-function damping of Coulomb friction, ``4h/(pi omega A)``."""
    extra = np.zeros((system.n, system.n))
    for fr, a in zip(system.friction, amp, strict=True):
        s = np.asarray(fr.selector, dtype=float)
        extra += 4 * fr.magnitude / (np.pi * omega * a) * np.outer(s, s)
    return extra


def _describing_function_amplitudes(system: PeriodicSystem, mesh: TimeMesh, b: Array,
                                    n_iter: int = 50) -> Array:
    """Fixed-point iteration on the equivalent-viscous amplitudes of the rubbing coordinates."""
    n, m = system.n, system.m
    omega = 2 * np.pi / system.period
    sel = np.array([np.asarray(fr.selector, dtype=float) for fr in system.friction])
    y = spla.splu(_linear_operator(system, mesh)).solve(b)
    amp = np.maximum(np.abs(sel @ _solution(mesh, y, n, m, True, 0, 0.0).harmonic("q", 1)),
                     1e-12)
    for _ in range(n_iter):
        extra = _equivalent_damping(system, omega, amp)
        y = spla.splu(_linear_operator(system, mesh, extra)).solve(b)
        new = np.abs(sel @ _solution(mesh, y, n, m, True, 0, 0.0).harmonic("q", 1))
        # below the break-away amplitude the describing function has no solution: keep a floor
        new = np.maximum(new, 1e-6 * amp.max())
        if np.all(np.abs(new - amp) <= 1e-4 * amp):
            return new
        amp = np.sqrt(amp * new)
    return amp


def _solution(mesh: TimeMesh, y: Array, n: int, m: int, converged: bool, iterations: int,
              residual: float, eps: Array | None = None) -> PeriodicSolution:
    yy = y.reshape(mesh.n_nodes, n + m)
    return PeriodicSolution(mesh, yy[:, :n].copy(), yy[:, n:].copy(), converged, iterations,
                            residual, np.zeros(0) if eps is None else np.asarray(eps))


def solve_periodic(system: PeriodicSystem, n_elements: int = 8, order: int = 5,
                   refine_tol: float = 1e-3, max_elements: int = 128,
                   **kwargs) -> PeriodicSolution:
    """FET solution with time-mesh refinement where Coulomb friction needs it.

    A linear system is solved once on the requested mesh (8 fifth-order elements resolve smooth
    periodic responses to ~1e-6).  With friction the response has stick-slip corners that a
    coarse time mesh cannot follow; the number of elements is doubled until the first harmonic of
    every rubbing coordinate changes by less than ``refine_tol`` (relative), up to
    ``max_elements``.  ``converged`` is False if that accuracy was not reached.

    Parameters
    ----------
    system : PeriodicSystem
    n_elements, order : int
        Starting mesh (paper: 8 elements of 5th order).
    refine_tol : float
        Relative change of the rubbing coordinates' first harmonic accepted as converged.
    max_elements : int
        Upper limit of the refinement.
    **kwargs
        Passed to :func:`solve_fet`.
    """
    sol = solve_fet(system, n_elements, order, **kwargs)
    if not system.friction:
        return sol
    sel = np.array([np.asarray(fr.selector, dtype=float) for fr in system.friction])
    ne = n_elements
    while ne * 2 <= max_elements:
        ne *= 2
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            finer = solve_fet(system, ne, order, **kwargs)
        a0 = sel @ sol.harmonic("q", 1)
        a1 = sel @ finer.harmonic("q", 1)
        change = float(np.max(np.abs(a1 - a0) / np.maximum(np.abs(a1), 1e-300)))
        sol = finer
        if change < refine_tol and finer.converged:
            return sol
    warnings.warn(f"FET time mesh not converged at {ne} elements", RuntimeWarning, stacklevel=2)
    return PeriodicSolution(sol.mesh, sol.q, sol.x, False, sol.iterations, sol.residual,
                            sol.friction_eps)
