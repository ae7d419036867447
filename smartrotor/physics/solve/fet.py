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

solved by its block-circulant structure (:class:`CirculantSolver`).  Coulomb friction is solved
as the nonlinearity it is: the linear periodic response is condensed onto the rubbing rates at
``order`` Gauss points per element (as many as the rate polynomial has coefficients, so sticking
is well posed), and the regularised Coulomb law there is solved by Newton iterations with
continuation on the regularisation, by one fixed path for every new set of equations
(:mod:`smartrotor.physics.solve.friction`; the solution of exactly the same equations is reused
from the :class:`FetWorkspace`).
:func:`magnitude_sensitivity` differentiates the converged solution with respect to the
friction magnitude.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache, partial
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import NDArray

from smartrotor.errors import InputError
from smartrotor.physics.solve.friction import (
    WARM_ITER,
    FrictionLaw,
    jacobian_solve,
    locked_factors,
    locked_factors_circulant,
    locked_moments,
    newton_friction,
    solve_canonical,
    switch_branch,
)
from smartrotor.physics.solve.system import PeriodicSystem, SeparableForcing

Array = NDArray[np.float64]


def _lagrange_basis(xi: Array, order: int) -> tuple[Array, Array]:
    """Lagrange polynomials on ``order + 1`` equispaced nodes of [0, 1] and their d/dxi."""
    nodes = np.linspace(0.0, 1.0, order + 1)
    L = np.ones((len(xi), order + 1))
    dL = np.zeros((len(xi), order + 1))
    for a in range(order + 1):
        others = [b for b in range(order + 1) if b != a]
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
        dL[:, a] /= denom
    return L, dL


@lru_cache(maxsize=16)
def _reference_element(order: int, n_gauss: int) -> tuple[Array, Array, Array, Array]:
    """Lagrange basis on equispaced nodes of [0, 1] at Gauss points.

    Returns
    -------
    xi, w : Gauss points and weights on [0, 1]
    L, dL : (n_gauss, order + 1) basis values and d/dxi
    """
    x, w = np.polynomial.legendre.leggauss(n_gauss)
    xi, w = 0.5 * (x + 1.0), 0.5 * w
    L, dL = _lagrange_basis(xi, order)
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
        """(n_elements, order + 1) global node index of each element node (read-only)."""
        return _connectivity(self.n_elements, self.order)

    def quadrature(self) -> tuple[Array, Array, Array, Array]:
        """Return Gauss times (n_el, n_g), weights [s], basis L and dL/dt [1/s] (read-only)."""
        return _quadrature(self.period, self.n_elements, self.order, self.n_gauss)

    @property
    def scalar_matrices(self) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        """Global ``Mt = int L L``, ``Dt = int L L'``, ``St = int L' L'`` (sparse)."""
        return _scalar_matrices(self.period, self.n_elements, self.order, self.n_gauss)


@lru_cache(maxsize=128)
def _connectivity(n_elements: int, order: int) -> Array:
    e = np.arange(n_elements)[:, None] * order + np.arange(order + 1)[None, :]
    e %= n_elements * order
    e.flags.writeable = False
    return e


@lru_cache(maxsize=128)
def _quadrature(period: float, n_el: int, order: int, n_gauss: int) -> tuple:
    xi, w, L, dL = _reference_element(order, n_gauss)
    h = period / n_el
    out = ((np.arange(n_el)[:, None] + xi[None, :]) * h, w * h, L, dL / h)
    for a in out:
        a.flags.writeable = False
    return out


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
class WidthReference:
    """Where the regularisation width of a friction solution was fixed.

    :func:`solve_periodic` fixes the width ``eps`` of the regularised ``sgn`` on its first
    (coarsest) mesh as the fixed point ``eps = eps_relative * max|v|`` of that mesh's solution
    (``v`` the rubbing rates at the Gauss points) and solves every finer mesh with the same
    width, so that their differences measure the time discretisation alone.  The width therefore
    depends on the friction magnitude through that solution; :func:`magnitude_sensitivity`
    differentiates it from what is kept here.

    Attributes
    ----------
    n_elements : int
        Time elements of the mesh on which the width was fixed.
    moments : ndarray
        Friction moments on that mesh at its Gauss points (the Newton unknowns ``phi``).
    eps_relative : float
        The fixed point's ratio of width to peak sliding rate.
    kind : {"fixed point", "frictionless", "given"}
        ``eps = eps_relative * max|v|`` of the solution; ``eps_relative`` times the peak
        frictionless rate (a joint stuck for the whole cycle on that mesh); or given by the
        caller (``solve_fet(..., warm_start=...)``): the last two do not depend on the magnitude.
    """

    n_elements: int
    moments: Array
    eps_relative: float
    kind: str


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
    frictionless_amplitude : ndarray
        First-harmonic amplitude of each rubbing coordinate without friction (the linear solution
        the friction iterations start from); empty without friction.
    orbit_stable : bool
        False if the periodic solution with friction is known to be unstable: its Newton
        Jacobian has an odd number of negative real eigenvalues (a Floquet multiplier > 1) and no
        stable branch was found (see :func:`switch_branch`).  Always True without friction (the
        stability of the linear system is a separate eigen-analysis).
    friction_moment : ndarray, shape (n_friction, k)
        Coulomb moment of each friction term at those times (the Newton unknowns ``phi``).
    stuck : bool
        The joints stick for the whole cycle (the exact Coulomb solution; no regularisation).
    width_reference : WidthReference or None
        Where ``friction_eps`` was fixed (None without friction).
    """

    mesh: TimeMesh
    q: Array
    x: Array
    converged: bool
    iterations: int
    residual: float
    friction_eps: Array
    frictionless_amplitude: Array = dataclasses.field(default_factory=lambda: np.zeros(0))
    orbit_stable: bool = True
    friction_moment: Array = dataclasses.field(default_factory=lambda: np.zeros((0, 0)))
    stuck: bool = False
    width_reference: WidthReference | None = None

    @property
    def friction_times(self) -> Array:
        """Times of the friction unknowns (``order`` Gauss points per element) [s]."""
        m = self.mesh
        return _gauss_times(TimeMesh(m.period, m.n_elements, m.order, m.order))

    def evaluate(self, t: Array, derivative: int = 0) -> tuple[Array, Array]:
        """Interpolate ``q`` (or its first derivative) and ``x`` at arbitrary times ``t``."""
        mesh = self.mesh
        t = np.mod(np.asarray(t, dtype=float), mesh.period)
        e = np.minimum((t / mesh.h).astype(int), mesh.n_elements - 1)
        xi = t / mesh.h - e
        L, dL = _lagrange_basis(xi, mesh.order)
        dL = dL / mesh.h
        conn = mesh.connectivity()[e]
        basis = L if derivative == 0 else dL
        q = np.einsum("ka,kan->kn", basis, self.q[conn])
        x = np.einsum("ka,kam->km", L, self.x[conn])
        return q, x

    def sample(self, n_points: int, row: Array | None = None) -> Array:
        """``q`` at ``n_points`` equally spaced times from 0 to T (both ends), shape (k, n).

        The same values as ``evaluate(np.linspace(0, T, n_points))[0]``; the interpolation
        weights depend on the mesh shape only and are kept between calls.  With ``row`` (n,),
        the combination ``q @ row`` only, shape (k,).
        """
        nodes, basis = _uniform_samples(self.mesh.n_elements, self.mesh.order, n_points)
        if row is not None:
            return np.einsum("ka,ka->k", basis, (self.q @ row)[nodes])
        return np.einsum("ka,kan->kn", basis, self.q[nodes])

    def harmonic(self, values: str = "q", k: int = 1) -> Array:
        """Complex Fourier coefficient of harmonic ``k`` of the period, per DOF/state.

        ``y(t) ~ Re(c e^{i k 2 pi t / T})``, i.e. ``|c|`` is the amplitude (half peak-to-peak of a
        pure sinusoid) and ``angle(c)`` the phase of a cosine.  Computed by Gauss quadrature of
        the FET interpolant.
        """
        mesh = self.mesh
        rows = _harmonic_rows(mesh.n_elements, mesh.order, mesh.n_gauss, k)
        data = self.q if values == "q" else self.x
        return rows @ data


@lru_cache(maxsize=64)
def _uniform_samples(n_elements: int, order: int, n_points: int) -> tuple[Array, Array]:
    """Nodes (n_points, p+1) and basis values interpolating uniform samples of [0, T]."""
    mesh = TimeMesh(1.0, n_elements, order, order)
    t = np.mod(np.linspace(0.0, 1.0, n_points), 1.0)
    e = np.minimum((t / mesh.h).astype(int), n_elements - 1)
    basis, _ = _lagrange_basis(t / mesh.h - e, order)
    nodes = mesh.connectivity()[e]
    nodes.flags.writeable = False
    basis.flags.writeable = False
    return nodes, basis


@lru_cache(maxsize=64)
def _harmonic_rows(n_elements: int, order: int, n_gauss: int, k: int) -> Array:
    """Row (N,) of complex weights giving harmonic ``k`` from nodal values (period-free)."""
    mesh = TimeMesh(1.0, n_elements, order, n_gauss)
    t, w, L, _ = mesh.quadrature()
    phase = np.exp(-2j * np.pi * k * t)                               # (e, g)
    scale = 2.0 if k else 1.0                                         # over a period of 1
    contrib = scale * np.einsum("g,eg,ga->ea", w, phase, L)
    rows = np.zeros(mesh.n_nodes, dtype=complex)
    np.add.at(rows, mesh.connectivity(), contrib)
    rows.flags.writeable = False
    return rows


def _system_blocks(system: PeriodicSystem) -> tuple[Array, Array, Array]:
    """Return the (n+m)-square blocks multiplying ``int L'L'``, ``int L L'`` and ``int L L``."""
    n, m = system.n, system.m
    s_sys = np.zeros((n + m, n + m))
    s_sys[:n, :n] = -system.M
    d_sys = np.zeros_like(s_sys)
    d_sys[:n, :n] = system.C
    d_sys[n:, :n] = -system.Bv
    d_sys[n:, n:] = np.eye(m)
    m_sys = np.zeros_like(s_sys)
    m_sys[:n, :n] = system.K
    m_sys[:n, n:] = -system.G
    m_sys[n:, :n] = -system.Bq
    m_sys[n:, n:] = -system.A
    return s_sys, d_sys, m_sys


def _linear_operator(system: PeriodicSystem, mesh: TimeMesh) -> sp.csc_matrix:
    """Global FET matrix J (sparse), ``J Y = b``; used for checks and residuals."""
    mt, dt, st = mesh.scalar_matrices
    s_sys, d_sys, m_sys = _system_blocks(system)
    return (sp.kron(st, s_sys) + sp.kron(dt, d_sys) + sp.kron(mt, m_sys)).tocsc()


@lru_cache(maxsize=16)
def _element_time_matrices(order: int, n_gauss: int) -> tuple[Array, Array, Array]:
    """``int L' L'``, ``int L L'``, ``int L L`` of one element of unit length, (p+1) square."""
    _, w, L, dL = _reference_element(order, n_gauss)
    return tuple(np.einsum("g,ga,gb->ab", w, a, b) for a, b in ((dL, dL), (L, dL), (L, L)))


def unit_element_matrices(system: PeriodicSystem, order: int, n_gauss: int) -> tuple:
    """Element matrices of a unit-length time element: ``(St, Dt, Mt)`` Kronecker the system.

    Each is ``(order + 1) (n + m)`` square and real; the element matrix of a time element of
    length h is ``St / h + Dt + h Mt``.  They depend on the system and the basis only, so one set
    serves every period and number of elements (:class:`CirculantSolver`).
    """
    return tuple(np.kron(t, sysm) for t, sysm in zip(_element_time_matrices(order, n_gauss),
                                                     _system_blocks(system), strict=True))


#: condition number (equilibrated) of the element-interior block above which
#: :class:`CirculantSolver` does not condense (the element's two-point problem in time is near
#: resonance); the bundled rotors' blocks are at 1e3-1e5
_CONDENSE_COND = 1e8


class CirculantSolver:
    """Solve the FET equations ``J Y = b`` by the block-circulant structure of J.

    On a uniform periodic time mesh every element is the same, so J is block circulant over the
    elements.  The nodes inside an element are coupled only to that element's two end nodes, so
    they are first eliminated (static condensation, one real factorisation of the
    ``(order - 1)(n + m)`` square interior block for every element); what remains couples each
    element's end node to its neighbours'.  A discrete Fourier transform over the elements splits
    that into ``n_elements`` independent ``(n + m)`` square complex systems, of which only half
    are solved (the others are complex conjugates); their inverses are formed once and applied
    as a batched product.  The cost grows linearly with the number of elements, and the
    per-element work is two real matrix products over all elements at once.

    The interior block is the element's two-point problem in time with both ends held, which is
    singular when a damped natural period of the system is twice the element length (or a
    fraction of that); where its condition number (after equilibration) exceeds
    ``_CONDENSE_COND``, the element's own
    nodes are kept and the Fourier transform is taken over the ``order (n + m)`` unknowns of
    each element instead (``condensed`` False; the same solution, a larger dense system).
    """

    def __init__(self, system: PeriodicSystem, mesh: TimeMesh,
                 unit_blocks: tuple | None = None) -> None:
        if mesh.n_elements < 3:
            raise InputError("the circulant solver needs at least 3 time elements")
        self.mesh = mesh
        nt = self.nt = system.n + system.m
        p, ne = mesh.order, mesh.n_elements
        self.ne = ne
        self.block = p * nt
        if unit_blocks is None:
            unit_blocks = unit_element_matrices(system, p, mesh.n_gauss)
        u_s, u_d, u_m = unit_blocks
        h = mesh.h
        elem = u_s / h + u_d + h * u_m                     # element matrix, (p + 1) nt square
        z = np.exp(2j * np.pi * np.arange(ne // 2 + 1) / ne)[:, None, None]
        b0, inner, b1 = slice(0, nt), slice(nt, p * nt), slice(p * nt, (p + 1) * nt)
        self.condensed = False
        if p > 1:
            # equilibrated (rows, then columns, to unit largest entry): the structural DOFs
            # and the aerodynamic states have very different scales
            e_ii = elem[inner, inner]
            rs = 1.0 / np.max(np.abs(e_ii), axis=1)
            cs = 1.0 / np.max(np.abs(e_ii * rs[:, None]), axis=0)
            scaled = e_ii * rs[:, None] * cs[None, :]
            inv_scaled = np.linalg.inv(scaled)
            cond = np.linalg.norm(scaled, 1) * np.linalg.norm(inv_scaled, 1)
            self.condensed = bool(np.isfinite(cond) and cond < _CONDENSE_COND)
            inv_ii = inv_scaled * cs[:, None] * rs[None, :]
        if self.condensed:
            self.inv_ii = inv_ii
            e_0i, e_1i = elem[b0, inner], elem[b1, inner]
            f0, f1 = inv_ii @ elem[inner, b0], inv_ii @ elem[inner, b1]
            self.e_01i = np.vstack([e_0i, e_1i])                     # end rows on the interior
            self.f01 = np.hstack([f0, f1])                           # interior per end value
            s00 = elem[b0, b0] - e_0i @ f0
            s01 = elem[b0, b1] - e_0i @ f1
            s10 = elem[b1, b0] - e_1i @ f0
            s11 = elem[b1, b1] - e_1i @ f1
            # element e-1 ends and element e starts on boundary node e: J_B(z) y_B = r_B
            self.matrices = None
            self.inverse = np.linalg.inv((s00 + s11)[None] + s01[None] * z + s10[None] / z)
        else:
            # cell e: nodes 0..p-1 of element e (its last node is node 0 of cell e+1)
            same = elem[:p * nt, :p * nt].copy()
            same[b0, b0] += elem[b1, b1]
            nxt = np.zeros((p * nt, p * nt))
            nxt[:, b0] = elem[:p * nt, b1]
            prev = np.zeros((p * nt, p * nt))
            prev[b0, :] = elem[b1, :p * nt]
            self.matrices = same[None] + nxt[None] * z + prev[None] / z
            self.inverse: Array | None = None
        self.solves = 0

    @property
    def nbytes(self) -> int:
        """Memory held by the solver's matrices [bytes]."""
        held = [self.inverse, self.matrices]
        if self.condensed:
            held += [self.inv_ii, self.e_01i, self.f01]
        return int(sum(a.nbytes for a in held if a is not None))

    def solve(self, b: Array) -> Array:
        """Solve for one right-hand side (size,) or several (size, r)."""
        vector = b.ndim == 1
        self.solves += 1
        y = self._solve_condensed(b) if self.condensed else self._solve_cells(b)
        y = y.reshape(b.shape[0], -1)
        return y[:, 0] if vector else y

    def _solve_condensed(self, b: Array) -> Array:
        ne, nt, p = self.ne, self.nt, self.mesh.order
        rhs = b.reshape(ne, p, nt, -1)
        r = rhs.shape[3]
        ni = (p - 1) * nt
        # (dof, element * column) layouts for single matrix products over all elements
        b_b = rhs[:, 0].transpose(1, 0, 2).reshape(nt, ne * r)
        b_i = rhs[:, 1:].reshape(ne, ni, r).transpose(1, 0, 2).reshape(ni, ne * r)
        w = self.inv_ii @ b_i                                         # interior, ends held
        t = (self.e_01i @ w).reshape(2, nt, ne, r)
        r_b = b_b.reshape(nt, ne, r) - t[0] - np.roll(t[1], 1, axis=1)
        rh = np.fft.rfft(r_b, axis=1).transpose(1, 0, 2)              # (k, nt, r)
        y_b = np.fft.irfft(self.inverse @ rh, n=ne, axis=0)            # (e, nt, r)
        y_bt = y_b.transpose(1, 0, 2)
        ends = np.concatenate([y_bt, np.roll(y_bt, -1, axis=1)]).reshape(2 * nt, ne * r)
        y_i = (w - self.f01 @ ends).reshape(ni, ne, r)
        out = np.empty((ne, p, nt, r))
        out[:, 0] = y_b
        out[:, 1:] = y_i.transpose(1, 0, 2).reshape(ne, p - 1, nt, r)
        return out

    def _solve_cells(self, b: Array) -> Array:
        """Solve without condensation: one ``order (n + m)`` square system per frequency.

        Solved by one batched LAPACK call (numpy's gufunc, no Python loop); from the second call
        on, the inverses are formed once and applied as a batched product.
        """
        rhs = b.reshape(self.ne, self.block, -1)
        bh = np.fft.rfft(rhs, axis=0)
        if self.inverse is None and self.solves > 1:
            self.inverse = np.linalg.inv(self.matrices)
            self.matrices = None                      # the inverse replaces them
        out = (self.inverse @ bh if self.inverse is not None
               else np.linalg.solve(self.matrices, bh))
        return np.fft.irfft(out, n=self.ne, axis=0)


def _load_vector(system: PeriodicSystem, mesh: TimeMesh, unit: bool = False) -> Array:
    """Load vector ``b`` of the FET equations (element loads summed onto the shared nodes).

    ``unit``: of a :class:`SeparableForcing` at unit amplitude (``b / forcing.amplitude``).
    """
    n, m = system.n, system.m
    ne, p = mesh.n_elements, mesh.order
    t, w, L, _ = mesh.quadrature()
    b = np.zeros((ne, p, n + m))
    wl = (w[:, None] * L).T                                         # (node, gauss)
    forcing = system.forcing
    if isinstance(forcing, SeparableForcing):
        # element integrals of the signals, then times the loads (n_signals columns, not n)
        s = np.asarray(forcing.signals(t.ravel()), dtype=float).reshape(ne, t.shape[1], -1)
        fe = np.matmul(wl, s) @ forcing.loads
        parts = [(slice(0, n), fe if unit else forcing.amplitude * fe)]
    else:
        parts = [(slice(0, n), np.matmul(wl, system.force(t.ravel()).reshape(ne, -1, n)))]
    if m and system.state_forcing is not None:
        parts.append((slice(n, n + m),
                      np.matmul(wl, system.state_force(t.ravel()).reshape(ne, -1, m))))
    for cols, fe in parts:                                          # (element, node, dof)
        b[:, :, cols] = fe[:, :p]
        # the last node of element e-1 is the first of element e (periodically)
        b[1:, 0, cols] += fe[:-1, p]
        b[0, 0, cols] += fe[-1, p]
    return b.ravel()


def _forcing_key(system: PeriodicSystem) -> tuple | None:
    """Return a value equal for systems with equal unit FET load vectors on a mesh (None: unknown).

    The shape key of a :class:`SeparableForcing` that has one, and no state forcing: the same
    drive at any amplitude on the same (period, mesh) -- a point predicted again, the
    identification varying the friction coefficient, a voltage sweep -- then reuses the unit
    load vector and its response instead of integrating the signals and solving again.
    """
    forcing = system.forcing
    if system.state_forcing is not None or not isinstance(forcing, SeparableForcing):
        return None
    return forcing.shape_key()


def _friction_operators(system: PeriodicSystem, mesh: TimeMesh) -> tuple[sp.csc_matrix,
                                                                           sp.csr_matrix]:
    """Load and rate operators of the friction terms at the Gauss points.

    ``P`` (size x k*Ng): generalised load of unit friction moments ``phi`` at the Gauss points
    (``N = -s phi``, so the FET equations read ``J Y = b - P phi``); ``D`` (k*Ng x size): the
    rubbing rates ``s . q'`` at the Gauss points from the nodal unknowns.

    A friction unknown (term k, element e, Gauss point g) touches the ``order + 1`` nodes of its
    element times the nonzero entries of the term's selector, the same number for every
    unknown: with two elements or more those rows are distinct, so the compressed matrices are
    written directly (each column of P and each row of D sorted, as a conversion from
    coordinates would give them) instead of being converted from coordinates.
    """
    if mesh.n_elements < 2:                 # an element's last node is its first: coordinates
        return _friction_operators_coo(system, mesh)
    nt, w, L, dL, conn, size, kg = _friction_layout(system, mesh)
    ne, p1 = conn.shape
    ng = len(w)
    index, load, rate = [], [], []
    for fr in system.friction:
        s = np.asarray(fr.selector, dtype=float)
        nz = np.flatnonzero(s)
        # (e, g, a, i): the unknown (e, g) at node a of its element, selector entry i
        rows = (conn[:, None, :, None] * nt + nz[None, None, None, :])
        index.append(np.broadcast_to(rows, (ne, ng, p1, nz.size)).reshape(ne * ng, -1))
        load.append(np.broadcast_to(((w[:, None] * L)[:, :, None] * s[nz])[None],
                                    (ne, ng, p1, nz.size)).reshape(ne * ng, -1))
        rate.append(np.broadcast_to((dL[:, :, None] * s[nz])[None],
                                    (ne, ng, p1, nz.size)).reshape(ne * ng, -1))
    width = {a.shape[1] for a in index}
    if len(width) > 1:                      # terms of different selector sizes: coordinates
        return _friction_operators_coo(system, mesh)
    index, load, rate = (np.concatenate(a) for a in (index, load, rate))
    # sorted already but in each term's last element, whose last node is node 0: its entries
    # come first
    last = (np.arange(len(system.friction))[:, None] * ne * ng
            + (ne - 1) * ng + np.arange(ng)[None, :]).ravel()
    shift = index.shape[1] // p1
    for a in (index, load, rate):
        a[last] = np.roll(a[last], shift, axis=1)
    pointer = np.arange(kg + 1) * index.shape[1]
    flat = index.ravel()
    p_op = sp.csc_matrix((load.ravel(), flat, pointer), shape=(size, kg))
    d_op = sp.csr_matrix((rate.ravel(), flat, pointer), shape=(kg, size))
    p_op.has_sorted_indices = d_op.has_sorted_indices = True
    return p_op, d_op


def _friction_layout(system: PeriodicSystem, mesh: TimeMesh) -> tuple:
    """States per node, quadrature, connectivity, FET size and friction unknowns of a mesh."""
    nt = system.n + system.m
    _, w, L, dL = mesh.quadrature()
    conn = mesh.connectivity()
    return (nt, w, L, dL, conn, mesh.n_nodes * nt,
            len(system.friction) * conn.shape[0] * len(w))


def _friction_operators_coo(system: PeriodicSystem, mesh: TimeMesh) -> tuple[sp.csc_matrix,
                                                                               sp.csr_matrix]:
    """:func:`_friction_operators` from coordinates (duplicate entries summed)."""
    nt, w, L, dL, conn, size, kg = _friction_layout(system, mesh)
    ne, p1 = conn.shape
    ng = len(w)
    rows_p, cols_p, vals_p = [], [], []
    rows_d, cols_d, vals_d = [], [], []
    shape3 = (ne, ng, p1)
    for k, fr in enumerate(system.friction):
        s = np.asarray(fr.selector, dtype=float)
        col = k * ne * ng + np.arange(ne)[:, None] * ng + np.arange(ng)[None, :]   # (e, g)
        col3 = np.broadcast_to(col[:, :, None], shape3).ravel()
        for i in np.flatnonzero(s):
            y_index = np.broadcast_to((conn * nt + i)[:, None, :], shape3).ravel()
            rows_p.append(y_index)
            cols_p.append(col3)
            vals_p.append(np.broadcast_to((w[:, None] * L * s[i])[None], shape3).ravel())
            rows_d.append(col3)
            cols_d.append(y_index)
            vals_d.append(np.broadcast_to((dL * s[i])[None], shape3).ravel())
    p_op = sp.csc_matrix((np.concatenate(vals_p), (np.concatenate(rows_p),
                                                   np.concatenate(cols_p))), shape=(size, kg))
    d_op = sp.csr_matrix((np.concatenate(vals_d), (np.concatenate(rows_d),
                                                   np.concatenate(cols_d))), shape=(kg, size))
    return p_op, d_op


# --------------------------------------------------------------------------------------------
# Operators kept between solves
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _LastSolution:
    """A converged friction solution and the equations it solves (rates, magnitudes, width)."""

    v_lin: Array
    magnitude: Array
    width: float | None
    moments: Array              # over magnitude
    eps: float
    sign: int
    stable: bool
    width_moments: Array | None


@dataclass
class FrictionOperator:
    """How the periodic response of one FET operator answers the friction moments.

    Attributes
    ----------
    mesh : TimeMesh
        The friction unknowns' mesh: ``order`` Gauss points per element.
    load, rate : sparse matrix
        ``P`` and ``D`` of :func:`_friction_operators`.
    influence : ndarray or _Influence, shape (k, k)
        ``H = D J^-1 P``, rubbing rates per unit friction moment at the Gauss points.
    row_size : ndarray, shape (k,)
        ``max_j |H_ij|`` (the scale of each row, for the condensed Newton step).
    response0 : ndarray or None
        Responses to the unit moments of element 0 (block-circulant solver only), and
    response0_hat : ndarray or None
        their discrete Fourier transform over the cells (for :func:`_friction_response`).
    locked : tuple or None
        Factors of H for :func:`locked_moments` (made on first use).
    last : _LastSolution or None
        The last converged friction solution on this operator, with the equations it solves:
        reused when exactly the same equations come again (:meth:`repeat`).
    harmonic0 : ndarray or None
        First harmonic of ``q`` in each element-0 response (made on first use).
    selectors : ndarray, shape (n_terms, n)
        The terms' selectors (for :meth:`rates`).
    last_rates : tuple or None
        The last linear response and its rubbing rates (:meth:`linear_rates`).
    last_law : FrictionLaw or None
        The friction law of the last terms solved for (:meth:`law`; the same term objects
        again in the meshes of one refinement and in repeated predictions).
    """

    mesh: TimeMesh
    load: sp.csc_matrix
    rate: sp.csr_matrix
    influence: Any
    row_size: Array
    response0: Array | None = None
    response0_hat: Array | None = None
    locked: tuple | None = None
    last: _LastSolution | None = None
    harmonic0: Array | None = None
    selectors: Array | None = None
    last_rates: tuple | None = None
    last_law: FrictionLaw | None = None

    def law(self, terms: tuple) -> FrictionLaw:
        """Return the friction law of ``terms`` at the Gauss points (kept for the same terms)."""
        kept = self.last_law
        if kept is not None and len(kept.terms) == len(terms) and all(
                a is b for a, b in zip(kept.terms, terms, strict=True)):
            return kept
        law = FrictionLaw(terms, self.mesh.n_elements * self.mesh.n_gauss)
        self.last_law = law
        return law

    def linear_rates(self, y_lin: Array) -> Array:
        """:meth:`rates` of a linear response; kept for the last one (the same array again)."""
        if self.last_rates is not None and self.last_rates[0] is y_lin:
            return self.last_rates[1]
        v = self.rates(y_lin)
        self.last_rates = (y_lin, v)
        return v

    def repeat(self, v_lin: Array, magnitude: Array, width: float | None) -> _LastSolution | None:
        """Return the last solution if these are exactly its equations (else None)."""
        last = self.last
        if (last is not None and last.width == width and np.array_equal(last.v_lin, v_lin)
                and np.array_equal(last.magnitude, magnitude)):
            return last
        return None

    def rates(self, y: Array) -> Array:
        """Rubbing rates ``D y`` at the Gauss points (the product done on the rubbing coordinates).

        ``s_k . q'`` at each Gauss point from the nodal values: the rubbing coordinates at the
        nodes, gathered per element and differentiated with the basis (the same sum as the
        sparse ``D``, in another order).
        """
        mesh = self.mesh
        sel = self.selectors
        yq = y.reshape(mesh.n_nodes, -1)[:, :sel.shape[1]] @ sel.T        # (nodes, terms)
        _, _, _, dl = mesh.quadrature()
        v = np.einsum("ga,eak->keg", dl, yq[mesh.connectivity()])
        return v.reshape(-1)


@dataclass
class FetOperator:
    """The factorised FET operator of one (period, mesh, friction selectors).

    Attributes
    ----------
    mesh : TimeMesh
    solver : CirculantSolver or scipy.sparse.linalg.SuperLU
        Solves ``J Y = b``.
    friction : FrictionOperator or None
        Built on the first solve with friction.
    last_load, last_response : ndarray or None
        The last load vector solved for and its response (see :meth:`response`); of unit
        amplitude for a keyed :class:`SeparableForcing`.
    last_forcing : tuple or None
        The shape key of the forcing ``last_load`` was formed from, if it has one
        (:func:`_forcing_key`).
    """

    mesh: TimeMesh
    solver: Any
    friction: FrictionOperator | None = None
    last_load: Array | None = None
    last_response: Array | None = None
    last_forcing: tuple | None = None
    #: the last amplitude and ``amplitude * last_response`` (the same array for the same drive,
    #: so that what is kept per response array -- the linear rates -- is found again)
    last_scaled: tuple[float, Array] | None = None

    def scaled(self, scale: float | None, y: Array) -> Array:
        """``scale * y`` (``y`` the last response), the same array for the same scale."""
        if scale is None:
            return y
        kept = self.last_scaled
        if kept is not None and kept[0] == scale and y is self.last_response:
            return kept[1]
        out = scale * y
        self.last_scaled = (scale, out)
        return out

    def response(self, b: Array) -> Array | None:
        """``J^-1 b`` if ``b`` is exactly the last load solved for (None otherwise).

        The same drive meets the same operator again when only the friction magnitude changes
        (identification of ``mu``) or a point is predicted again; the solve is then skipped, and
        its result is the one it would give (the same arithmetic on the same numbers).
        """
        if self.last_load is not None and (self.last_load is b
                                           or np.array_equal(self.last_load, b)):
            return self.last_response
        return None

    @property
    def nbytes(self) -> int:
        """Memory held by the dense arrays of this operator [bytes] (approximate)."""
        total = getattr(self.solver, "nbytes", 0)
        fr = self.friction
        if fr is not None:
            for a in (np.asarray(fr.influence), fr.response0, fr.response0_hat):
                total += 0 if a is None else a.nbytes
        return total


@dataclass
class FetWorkspace:
    """Factorised FET operators kept between solves of systems that differ in the forcing only.

    One workspace belongs to one set of matrices M, C, K, G, A, B (e.g. an assembled coupled
    model and the copies of it driven at other frequencies or voltages, or with other friction
    magnitudes).  It keeps the most recently used (period, mesh) operators, each with the
    friction influence matrices built for it and the last friction solution found on it (reused
    when exactly the same equations are solved again), and the unit-element matrices shared by
    every period.  Not for use by several threads at once (what it keeps is replaced without
    locks; :func:`smartrotor.physics.model.predict_sweep` parallelises with processes).

    Attributes
    ----------
    operators : OrderedDict
        (period, n_elements, order, n_gauss, friction selectors) -> :class:`FetOperator`.
    unit_blocks : dict
        (order, n_gauss) -> matrices of a unit element (:func:`unit_element_matrices`).
    max_entries : int
        Operators kept (least recently used dropped first); a refinement uses one per mesh.
    max_bytes : int
        Memory the kept operators may hold [bytes] (a 128-element operator of the coupled
        model is about 10 MB); the most recent one is always kept.
    """

    operators: OrderedDict = dataclasses.field(default_factory=OrderedDict)
    unit_blocks: dict = dataclasses.field(default_factory=dict)
    max_entries: int = 16
    max_bytes: int = 64 * 2**20

    def trim(self) -> None:
        """Drop the least recently used operators beyond ``max_entries`` or ``max_bytes``."""
        ops = self.operators
        while len(ops) > 1 and (len(ops) > self.max_entries
                                or sum(op.nbytes for op in ops.values()) > self.max_bytes):
            ops.popitem(last=False)


def _selectors(system: PeriodicSystem) -> tuple:
    return tuple(np.asarray(fr.selector, dtype=float).tobytes() for fr in system.friction)


def _operator(system: PeriodicSystem, mesh: TimeMesh,
              workspace: FetWorkspace | None) -> FetOperator:
    """Factorised FET operator of ``system`` on ``mesh``, from ``workspace`` if it has it.

    The key includes the selectors of the active friction terms (terms with zero magnitude are
    dropped before this), so two systems that differ in which joints rub do not share friction
    operators; the matrices themselves must be those the workspace was made for.
    """
    key = (mesh.period, mesh.n_elements, mesh.order, mesh.n_gauss, _selectors(system))
    store = None if workspace is None else workspace.operators
    if store is not None and key in store:
        store.move_to_end(key)
        return store[key]
    if mesh.n_elements > 2:
        unit = None
        if workspace is not None:
            units = workspace.unit_blocks
            unit = units.get((mesh.order, mesh.n_gauss))
            if unit is None:
                unit = units[(mesh.order, mesh.n_gauss)] = unit_element_matrices(
                    system, mesh.order, mesh.n_gauss)
        solver = CirculantSolver(system, mesh, unit)
    else:
        solver = spla.splu(_linear_operator(system, mesh))
    op = FetOperator(mesh, solver)
    if store is not None:
        store[key] = op
        workspace.trim()
    return op


def _linear_response(system: PeriodicSystem, op: FetOperator) -> Array:
    """``y_lin = J^-1 b`` of the system's load ``b``; the friction operator built on first use.

    The load vector is formed by :func:`_load_vector`, or is the operator's last one when the
    system's forcing has the key of the forcing that one was formed from (:func:`_forcing_key`);
    ``op.last_load``, ``op.last_forcing`` and ``op.last_response`` are then this system's.
    On a block-circulant operator the load and the unit moments of element 0 are solved in one
    batched call the first time (the influence matrix is gathered from those by time shifts).
    """
    key = _forcing_key(system)
    # a keyed forcing: its unit-amplitude load and response, times the amplitude (the same
    # arithmetic whatever was solved before, so a sweep over voltage equals cold solves)
    scale = system.forcing.amplitude if key is not None else None
    if key is not None and op.last_forcing == key:
        b = op.last_load
    else:
        b = _load_vector(system, op.mesh, unit=key is not None)
    if not system.friction or op.friction is not None:
        y_lin = op.response(b)
        if y_lin is None:
            y_lin = op.solver.solve(b)
            op.last_load, op.last_response, op.last_scaled = b, y_lin, None
        op.last_forcing = key                   # `last_load` is (equal to) `b`
        return op.scaled(scale, y_lin)
    n_terms = len(system.friction)
    mesh = op.mesh
    # friction at `order` Gauss points per element: the rate has `order` coefficients there
    fmesh = TimeMesh(mesh.period, mesh.n_elements, mesh.order, mesh.order)
    p_op, d_op = _friction_operators(system, fmesh)
    resp0 = resp0_hat = locked = None
    if isinstance(op.solver, CirculantSolver):
        cols = _element_columns(n_terms, fmesh)
        both = op.solver.solve(np.column_stack([b, p_op[:, cols].toarray()]))
        y_lin, resp0 = both[:, 0], both[:, 1:]
        h0 = np.asarray(d_op @ resp0)
        h = _gather_influence(h0, n_terms, fmesh)
        row_size = _influence_row_size(h0, n_terms, fmesh)
        locked = locked_factors_circulant(h0, n_terms, fmesh.n_elements, fmesh.n_gauss)
        resp0_hat = np.fft.rfft(resp0.reshape(fmesh.n_elements, -1, resp0.shape[1]), axis=0)
    else:
        y_lin = op.solver.solve(b)
        h = np.ascontiguousarray(d_op @ op.solver.solve(p_op.toarray()))
        row_size = np.max(np.abs(h), axis=1)
    if resp0 is not None and h.shape[0] >= _FFT_PRODUCT:
        h = _Influence(h, n_terms, fmesh)
    op.friction = FrictionOperator(
        fmesh, p_op, d_op, h, row_size, resp0, resp0_hat, locked,
        selectors=np.array([np.asarray(fr.selector, dtype=float) for fr in system.friction]))
    op.last_load, op.last_response, op.last_forcing, op.last_scaled = b, y_lin, key, None
    return op.scaled(scale, y_lin)


class _Influence:
    """``H`` of a block-circulant operator, applied by FFT when it is large.

    Dense where the Newton steps need its entries (``h[rows, cols]``, ``np.asarray(h)``); the
    product ``h @ phi`` uses the block-circulant structure (``H[e, e'] = C[e - e']``): the
    transforms over the elements of the first block column and of ``phi``, one batched product
    of ``n_terms * n_gauss`` square blocks and the inverse transform, instead of the dense
    product (the same to round-off; cheaper above a few hundred unknowns).
    """

    def __init__(self, dense: Array, n_terms: int, mesh: TimeMesh) -> None:
        self.dense = dense
        self.shape = dense.shape
        ne, ng = mesh.n_elements, mesh.n_gauss
        self.ne, self.width = ne, n_terms * ng
        self.n_terms, self.ng = n_terms, ng
        blocks = dense[:, _element_columns(n_terms, mesh)]           # column block of element 0
        blocks = blocks.reshape(n_terms, ne, ng, -1).transpose(1, 0, 2, 3).reshape(
            ne, self.width, self.width)
        self.hat = np.fft.rfft(blocks, axis=0)

    def __array__(self, dtype=None, copy=None) -> Array:
        return self.dense if dtype is None else self.dense.astype(dtype)

    def __getitem__(self, index):
        return self.dense[index]

    def __matmul__(self, phi: Array) -> Array:
        k, ne, ng = self.n_terms, self.ne, self.ng
        f = phi.reshape(k, ne, ng).transpose(1, 0, 2).reshape(ne, self.width)
        out = np.fft.irfft(self.hat @ np.fft.rfft(f, axis=0)[:, :, None], n=ne, axis=0)
        return out.reshape(ne, k, ng).transpose(1, 0, 2).reshape(-1)


#: friction unknowns from which ``H phi`` is done by FFT (:class:`_Influence`)
_FFT_PRODUCT = 256


def _element_columns(n_terms: int, mesh: TimeMesh) -> Array:
    """Return the indices of the friction unknowns of element 0 (all terms and Gauss points)."""
    ne, ng = mesh.n_elements, mesh.n_gauss
    return (np.arange(n_terms)[:, None] * ne * ng + np.arange(ng)[None, :]).ravel()


def _gather_influence(h0: Array, n_terms: int, mesh: TimeMesh) -> Array:
    """Rubbing rates at the Gauss points per unit friction moment, ``H = D J^-1 P``, from ``h0``.

    With the block-circulant solver the system is time-invariant on a uniform mesh, so a unit
    moment at a Gauss point of element ``e`` gives the response to the same moment in element 0
    shifted by ``e`` elements: only the ``n_terms * n_gauss`` columns of element 0 (``h0``) are
    solved and the rest of H is gathered from them (``ne`` times fewer solves than the direct
    product).
    """
    ne, ng = mesh.n_elements, mesh.n_gauss
    blocks = h0.reshape(n_terms, ne, ng, n_terms, ng)               # (k, e - e', g, k', g')
    # H[e, e'] = blocks[(e - e') % ne]: row e of blocks runs backwards through the shifts, so it
    # is a window of the reversed shifts repeated twice (reversed[m] = blocks[(ne - 1 - m) % ne],
    # row e = reversed[ne - 1 - e : 2 ne - 1 - e]); one strided copy into place (4-5 times
    # faster than gathering the shifts and copying the transposed result, the same values)
    reversed_ = np.concatenate([blocks[:, ::-1], blocks[:, ::-1]], axis=1)
    windows = sliding_window_view(reversed_, ne, axis=1)[:, ne - 1::-1]  # (k, e, g, k', g', e')
    h = np.empty((n_terms, ne, ng, n_terms, ne, ng))
    h[...] = windows.transpose(0, 1, 2, 3, 5, 4)                     # (k, e, g, k', e', g')
    return h.reshape(n_terms * ne * ng, n_terms * ne * ng)


def _influence_row_size(h0: Array, n_terms: int, mesh: TimeMesh) -> Array:
    """``max_j |H_ij|`` of :func:`_gather_influence`'s H, from its element-0 columns ``h0``.

    Every row of H holds the same values as the corresponding row of the element-0 column
    blocks at all shifts, so its largest entry is independent of the element: exactly the
    value of the dense row maximum, without forming H.
    """
    ne, ng = mesh.n_elements, mesh.n_gauss
    blocks = np.abs(h0.reshape(n_terms, ne, ng, n_terms * ng))       # (k, shift, g, k' g')
    per_row = blocks.max(axis=(1, 3))                                # (k, g)
    return np.broadcast_to(per_row[:, None, :], (n_terms, ne, ng)).reshape(-1).copy()


def _friction_response(resp0: Array, phi: Array, n_terms: int, mesh: TimeMesh,
                       resp0_hat: Array | None = None) -> Array:
    """``J^-1 P phi`` from the responses ``resp0`` to the unit moments of element 0.

    The response to the moments of element ``e`` is that of element 0 shifted by ``e`` cells,
    so the sum over elements is a circular convolution over the cells, done by FFT
    (``resp0_hat``: the transform of ``resp0`` over the cells, if already at hand).
    """
    ne, ng = mesh.n_elements, mesh.n_gauss
    if resp0_hat is None:
        resp0_hat = np.fft.rfft(resp0.reshape(ne, -1, n_terms * ng), axis=0)
    f = phi.reshape(n_terms, ne, ng).transpose(1, 0, 2).reshape(ne, n_terms * ng)
    out = np.fft.irfft(resp0_hat @ np.fft.rfft(f, axis=0)[:, :, None], n=ne, axis=0)
    return out.reshape(-1)


def _gauss_times(mesh: TimeMesh) -> Array:
    """Gauss times of a mesh, element by element (the order of the friction unknowns)."""
    return mesh.quadrature()[0].ravel()


def _solution(mesh: TimeMesh, y: Array, n: int, m: int, converged: bool, iterations: int,
              residual: float, eps: Array | None = None) -> PeriodicSolution:
    yy = y.reshape(mesh.n_nodes, n + m)
    return PeriodicSolution(mesh, yy[:, :n].copy(), yy[:, n:].copy(), converged, iterations,
                            residual, np.zeros(0) if eps is None else np.asarray(eps))


# --------------------------------------------------------------------------------------------
# Solving on one mesh, refinement, sensitivity
# --------------------------------------------------------------------------------------------

def _active_system(system: PeriodicSystem) -> PeriodicSystem:
    """Return the system without its friction terms of zero magnitude."""
    if any(fr.magnitude <= 0 for fr in system.friction):
        return dataclasses.replace(system, friction=tuple(fr for fr in system.friction
                                                          if fr.magnitude > 0))
    return system


def _interpolated_moments(coarse: PeriodicSolution, fmesh: TimeMesh) -> Array:
    """Friction moments of another mesh's solution at this mesh's Gauss points (in time).

    Where the flap sticks they are the holding moments, which the sign of a coarse-mesh rate
    cannot give back.
    """
    tg = _gauss_times(fmesh)
    t_old, phi_old = coarse.friction_times, coarse.friction_moment
    return np.concatenate([np.interp(tg, t_old, row, period=fmesh.period) for row in phi_old])


@dataclass
class _Level:
    """The friction solution on one mesh, before its full nodal response is formed.

    :func:`solve_periodic` compares the rubbing coordinates' first harmonic between meshes
    (:meth:`rubbing_harmonic`, from the moments directly) and forms the nodal solution
    (:meth:`solution`) of the mesh it accepts only.
    """

    system: PeriodicSystem
    mesh: TimeMesh
    op: FetOperator
    y_lin: Array
    phi: Array
    eps: float
    converged: bool
    iterations: int
    residual: float
    stable: bool
    stuck: bool
    width_reference: WidthReference
    _q1_lin: Array | None = dataclasses.field(default=None, repr=False, compare=False)

    @property
    def friction_eps(self) -> Array:
        return np.full(len(self.system.friction), self.eps)

    @property
    def friction_moment(self) -> Array:
        return self.phi.reshape(len(self.system.friction), -1)

    @property
    def friction_times(self) -> Array:
        return _gauss_times(self.op.friction.mesh)

    def _linear_harmonic(self) -> Array:
        """First harmonic of ``q`` in the linear response (formed once per level)."""
        if self._q1_lin is None:
            mesh, n = self.mesh, self.system.n
            rows = _harmonic_rows(mesh.n_elements, mesh.order, mesh.n_gauss, 1)
            self._q1_lin = rows @ self.y_lin.reshape(mesh.n_nodes, -1)[:, :n]
        return self._q1_lin

    def frictionless_amplitude(self) -> Array:
        """First-harmonic amplitude of each rubbing coordinate without friction."""
        return np.abs(self.op.friction.selectors @ self._linear_harmonic())

    def rubbing_harmonic(self) -> Array:
        """First harmonic of each rubbing coordinate (as ``sel @ solution().harmonic()``)."""
        q1 = self._linear_harmonic() - _moment_harmonic(self.op, self.phi, self.system)
        return self.op.friction.selectors @ q1

    def solution(self) -> PeriodicSolution:
        """Return the periodic solution on this mesh (nodal values)."""
        system, mesh = self.system, self.mesh
        n_terms = len(system.friction)
        y = self.y_lin - _moment_response(self.op, self.phi, n_terms)
        yy = y.reshape(mesh.n_nodes, system.n + system.m)
        return PeriodicSolution(mesh, yy[:, :system.n].copy(), yy[:, system.n:].copy(),
                                self.converged, self.iterations, float(self.residual),
                                self.friction_eps,
                                frictionless_amplitude=self.frictionless_amplitude(),
                                orbit_stable=self.stable, friction_moment=self.friction_moment,
                                stuck=self.stuck, width_reference=self.width_reference)


def _moment_harmonic(op: FetOperator, phi: Array, system: PeriodicSystem) -> Array:
    """First harmonic of ``q`` in ``J^-1 P phi`` (the response to the friction moments).

    The response to the moments of element ``e`` is that of element 0 delayed by ``e`` elements,
    so its first harmonic is element 0's times ``exp(-2 pi i e / n_elements)``: the harmonics of
    the element-0 responses (kept in the friction operator) applied to the first discrete
    Fourier coefficient of ``phi`` over the elements.
    """
    fop = op.friction
    mesh = op.mesh
    n_terms = len(system.friction)
    if fop.response0 is None:
        y = _moment_response(op, phi, n_terms).reshape(mesh.n_nodes, -1)[:, :system.n]
        return _harmonic_rows(mesh.n_elements, mesh.order, mesh.n_gauss, 1) @ y
    if fop.harmonic0 is None:
        rows = _harmonic_rows(mesh.n_elements, mesh.order, mesh.n_gauss, 1)
        r = fop.response0.reshape(mesh.n_nodes, -1, fop.response0.shape[1])[:, :system.n]
        fop.harmonic0 = np.einsum("N,Nnc->nc", rows, r)              # (n, terms * gauss)
    ne, ng = fop.mesh.n_elements, fop.mesh.n_gauss
    f = phi.reshape(n_terms, ne, ng).transpose(1, 0, 2).reshape(ne, n_terms * ng)
    return fop.harmonic0 @ (_first_dft_row(ne) @ f)


@lru_cache(maxsize=64)
def _first_dft_row(n: int) -> Array:
    """``exp(-2 pi i e / n)``, e = 0 ... n - 1: the first DFT coefficient's weights."""
    return np.exp(-2j * np.pi * np.arange(n) / n)


def _solve_level(system: PeriodicSystem, mesh: TimeMesh, eps_relative: float,
                 workspace: FetWorkspace | None, coarse) -> _Level | PeriodicSolution:
    """Periodic solution on one mesh; with friction at ``coarse``'s width if given.

    Without friction the :class:`PeriodicSolution` itself; with friction a :class:`_Level`
    (``coarse`` is a :class:`PeriodicSolution` or a :class:`_Level` of another mesh).
    """
    n, m = system.n, system.m
    op = _operator(system, mesh, workspace)
    y_lin = _linear_response(system, op)
    if not system.friction:
        return _solution(mesh, y_lin, n, m, True, 0, 0.0)
    fop = op.friction
    fmesh, h = fop.mesh, fop.influence
    n_terms = len(system.friction)
    v_lin = fop.linear_rates(y_lin)
    law = fop.law(system.friction)
    width = reference = coarse_phi = None
    if coarse is not None and len(coarse.friction_eps) == n_terms:
        width = coarse.eps if isinstance(coarse, _Level) else float(np.max(coarse.friction_eps))
        if coarse.friction_moment.size:
            coarse_phi = partial(_interpolated_moments, coarse, fmesh)
        reference = coarse.width_reference or WidthReference(
            coarse.mesh.n_elements, coarse.friction_moment, eps_relative, "given")
    if fop.locked is None and fmesh.n_elements * fmesh.n_gauss * n_terms == v_lin.size:
        fop.locked = locked_factors(h, n_terms, fmesh.n_elements, fmesh.n_gauss)
    # the last solution kept is of equations where the joint slides somewhere: if these are
    # the same equations, the whole-cycle stick test need not be made again
    repeat = fop.repeat(v_lin, law.magnitude, width)
    locked = None if repeat is not None else locked_moments(
        v_lin, h, law.magnitude, n_terms, fmesh.n_elements, fmesh.n_gauss, fop.locked)
    stable = True
    width_moments = None
    if locked is not None:
        # stuck for the whole cycle: the exact Coulomb solution, no regularisation needed
        phi, converged, iterations, res = locked, True, 0, 0.0
        eps = eps_relative * max(float(np.max(np.abs(v_lin))), 1e-300)
    else:
        if repeat is not None:
            # the same equations as the last solve on this operator: its solution, checked
            # (Newton from it takes no step)
            eps = repeat.eps
            phi, converged, iterations, res, sign = newton_friction(
                v_lin, h, law, repeat.moments * law.magnitude, eps, 1e-8, WARM_ITER,
                fop.row_size, repeat.sign)
            stable, width_moments = repeat.stable, repeat.width_moments
        if repeat is None or not converged:
            phi, eps, converged, iterations, res, sign = solve_canonical(
                v_lin, h, law, eps_relative, width, coarse_phi, fop.row_size)
            if width is None:
                width_moments = phi.copy()             # the width's fixed point is on it
            if converged and sign <= 0:
                switched, stable = switch_branch(v_lin, h, law, phi, eps, eps_relative,
                                                  row_size=fop.row_size)
                if switched is not None:
                    phi, eps, converged, more, res, sign = switched
                    iterations += more
            if converged:
                fop.last = _LastSolution(v_lin.copy(), law.magnitude.copy(), width,
                                         phi * law.inverse, eps, sign, stable, width_moments)
        if converged and not stable:
            warnings.warn("the periodic solution with friction is unstable (a Floquet "
                          "multiplier > 1) and no stable periodic solution was found from "
                          "it; a time-marching response would differ", RuntimeWarning,
                          stacklevel=3)
    if reference is None:
        moments = phi if width_moments is None else width_moments
        reference = WidthReference(mesh.n_elements, moments.reshape(n_terms, -1).copy(),
                                   eps_relative,
                                   "frictionless" if locked is not None else "fixed point")
    if not converged:
        warnings.warn(f"FET friction iterations did not converge (residual {res:.2e})",
                      RuntimeWarning, stacklevel=3)
    return _Level(system, mesh, op, y_lin, phi, float(eps), converged, iterations, float(res),
                  stable, locked is not None, reference)


def _moment_response(op: FetOperator, phi: Array, n_terms: int) -> Array:
    """``J^-1 P phi``: the periodic response to friction moments ``phi`` at the Gauss points."""
    fop = op.friction
    if fop.response0 is not None:
        return _friction_response(fop.response0, phi, n_terms, fop.mesh, fop.response0_hat)
    return op.solver.solve(fop.load @ phi)


def solve_fet(system: PeriodicSystem, n_elements: int = 8, order: int = 5,
              n_gauss: int | None = None, eps_relative: float = 1e-3,
              warm_start: PeriodicSolution | None = None,
              workspace: FetWorkspace | None = None) -> PeriodicSolution:
    """Periodic response of ``system`` by finite elements in time.

    Parameters
    ----------
    system : PeriodicSystem
        The equations (see :mod:`smartrotor.physics.solve.system`).
    n_elements : int
        Time elements per period (paper: 8).
    order : int
        Order of the Lagrange basis (paper: 5).
    n_gauss : int, optional
        Gauss points per element (default ``order + 5``, at least 10; friction is not polynomial).
    eps_relative : float
        Regularisation width of ``sgn`` relative to the peak sliding rate of the solution (a
        fixed point, see :func:`smartrotor.physics.solve.friction.solve_friction`); the width
        used is returned as ``PeriodicSolution.friction_eps`` so the time-marching reference
        solves the same equations.
    warm_start : PeriodicSolution, optional
        A solution of the same system on another mesh (e.g. coarser): its friction moments are a
        first guess and its width is used instead of the fixed point (as by
        :func:`solve_periodic`).
    workspace : FetWorkspace, optional
        Keeps the factorised operator, the friction influence matrices and the last load, linear
        response and friction solution of each (period, mesh) between calls; they are reused
        for exactly the same load or equations only (a new set of equations is solved by the
        same path as without a workspace, so the result does not depend on earlier solves).
        Only for systems with the same M, C, K, G, A, B (e.g. the workspace of a
        :class:`smartrotor.physics.coupled.CoupledModel`, whose copies differ in the forcing
        and the friction magnitude only).

    Returns
    -------
    PeriodicSolution
        ``converged`` is False (with a warning) if the friction iteration failed.
    """
    if n_elements < 1 or order < 1:
        raise InputError("n_elements and order must be >= 1")
    mesh = TimeMesh(system.period, n_elements, order, n_gauss or max(10, order + 5))
    out = _solve_level(_active_system(system), mesh, eps_relative, workspace, warm_start)
    return out.solution() if isinstance(out, _Level) else out


def solve_periodic(system: PeriodicSystem, n_elements: int = 8, order: int = 5,
                   refine_tol: float = 1e-3, max_elements: int = 512,
                   **kwargs) -> PeriodicSolution:
    """FET solution with time-mesh refinement where Coulomb friction needs it.

    A linear system is solved once on the requested mesh (8 fifth-order elements resolve smooth
    periodic responses to ~1e-6).  With friction the response has stick-slip corners that a
    coarse time mesh cannot follow; the number of elements is doubled until the first harmonic of
    every rubbing coordinate changes by less than ``refine_tol`` (relative; for a coordinate that
    sticks, relative to 1e-3 of its frictionless amplitude), up to ``max_elements``.
    ``converged`` is False if that accuracy was not reached.  The regularisation width is fixed
    on the first mesh and kept on the finer ones, so that the change measures the time
    discretisation alone; each mesh starts from the best of its previous solution (in the
    ``workspace``) and the coarser mesh's moments.

    Parameters
    ----------
    system : PeriodicSystem
    n_elements, order : int
        Starting mesh (paper: 8 elements of 5th order).
    refine_tol : float
        Relative change of the rubbing coordinates' first harmonic accepted as converged.
    max_elements : int
        Upper limit of the refinement (default 512: a brief stick at each reversal, shorter than
        an element, converges at first order and can need 256-512 elements; a 512-element
        friction solve holds a dense influence matrix of (5 * 512)^2 values, ~52 MB).
    **kwargs
        Passed to :func:`solve_fet` (``n_gauss``, ``eps_relative``, ``workspace``).
    """
    if not any(fr.magnitude > 0 for fr in system.friction):
        return solve_fet(system, n_elements, order, **kwargs)
    if n_elements < 1 or order < 1:
        raise InputError("n_elements and order must be >= 1")
    n_gauss = kwargs.pop("n_gauss", None) or max(10, order + 5)
    eps_relative = kwargs.pop("eps_relative", 1e-3)
    workspace = kwargs.pop("workspace", None)
    if kwargs:
        raise TypeError(f"unexpected arguments {sorted(kwargs)}")
    system = _active_system(system)

    def level(ne: int, coarse: _Level | None) -> tuple[_Level, list]:
        """Solve on ``ne`` elements; return the level and its warnings (said if it is accepted)."""
        mesh = TimeMesh(system.period, ne, order, n_gauss)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RuntimeWarning)
            out = _solve_level(system, mesh, eps_relative, workspace, coarse)
        return out, caught

    def accept(caught: list) -> None:
        for w in caught:   # the accepted mesh's warnings, not those of the coarser ones
            warnings.warn(w.message, w.category, stacklevel=3)

    sol, said = level(n_elements, None)
    # scale of the rubbing coordinates without friction: a flap that sticks converges to ~0
    scale = sol.frictionless_amplitude()
    ne = n_elements
    a1 = sol.rubbing_harmonic()
    while ne * 2 <= max_elements:
        ne *= 2
        finer, said = level(ne, sol if sol.converged else None)
        a0, a1 = a1, finer.rubbing_harmonic()
        change = float(np.max(np.abs(a1 - a0) / np.maximum(np.abs(a1), 1e-3 * scale + 1e-300)))
        sol = finer
        if change < refine_tol and finer.converged:
            accept(said)
            return sol.solution()
    accept(said)
    warnings.warn(f"FET time mesh not converged at {ne} elements", RuntimeWarning, stacklevel=2)
    return dataclasses.replace(sol.solution(), converged=False)


def magnitude_sensitivity(system: PeriodicSystem, solution: PeriodicSolution,
                          workspace: FetWorkspace | None = None, harmonic: int = 1) -> Array:
    """Differentiate a harmonic of ``q`` with respect to a common scale of the friction magnitudes.

    With every friction magnitude ``h_k`` replaced by ``s h_k`` (e.g. the hinge friction
    coefficient scaled by ``s``), returns ``d c / d s`` at ``s = 1``, ``c`` the complex
    harmonic ``harmonic`` of ``q`` (:meth:`PeriodicSolution.harmonic`), by implicit
    differentiation of the converged friction equations ``g(phi, s, eps) = 0`` of
    ``solution``'s mesh: one more solve with the Newton Jacobian ``I + diag(s h sgn') H``
    (condensed as in the Newton steps).  The regularisation width moves with ``s`` too, through
    its fixed point on the mesh it was fixed on (:class:`WidthReference`), which costs two more
    solves with that mesh's Jacobian; so the result is the derivative of what
    :func:`solve_periodic` returns for a scaled magnitude, on the same mesh.  For a joint stuck
    for the whole cycle the moments do not depend on the magnitude and the result is zero.

    The sign laws must depend on the rate and the width through ``rate / width`` (as
    ``tanh(rate / width)``), which gives their width derivative from their slope.

    Parameters
    ----------
    system : PeriodicSystem
        The system ``solution`` solves (magnitudes at ``s = 1``).
    solution : PeriodicSolution
        A converged solution of ``system`` with friction (:func:`solve_periodic` or
        :func:`solve_fet`).
    workspace : FetWorkspace, optional
        The workspace the solution was found with (its operators are reused; without one they
        are rebuilt).
    harmonic : int
        Harmonic of the period (1: the first).

    Returns
    -------
    ndarray, shape (n,), complex
        ``d c / d s`` per DOF.  For the amplitude of a coordinate ``a = |r . c|``:
        ``da/ds = Re(conj(r . c) (r . dc/ds)) / a``.

    Raises
    ------
    InputError
        If ``solution`` does not belong to ``system`` (its moments do not fit) or has not
        converged.
    """
    system = _active_system(system)
    n = system.n
    if not system.friction:
        return np.zeros(n, dtype=complex)
    if not solution.converged:
        raise InputError("magnitude_sensitivity needs a converged solution")
    n_terms = len(system.friction)
    mesh = solution.mesh
    if solution.friction_moment.shape != (n_terms, mesh.n_elements * mesh.order):
        raise InputError("the solution's friction moments do not fit the system's friction terms")
    if solution.stuck:
        return np.zeros(n, dtype=complex)
    eps = float(np.max(solution.friction_eps))
    op, v_lin = _friction_state(system, mesh, workspace)
    law = FrictionLaw(system.friction, op.friction.mesh.n_elements * mesh.order)
    ref = solution.width_reference
    deps = 0.0
    if ref is not None and ref.kind == "fixed point":
        rmesh = TimeMesh(mesh.period, ref.n_elements, mesh.order, mesh.n_gauss)
        rop, rv_lin = _friction_state(system, rmesh, workspace)
        rlaw = FrictionLaw(system.friction, ref.n_elements * mesh.order)
        deps = _width_derivative(rv_lin, rop.friction, rlaw, ref.moments.ravel(), eps,
                                 ref.eps_relative)
    fop = op.friction
    phi = solution.friction_moment.ravel()
    v = v_lin - fop.influence @ phi
    slope = law.slope(v, eps)
    d = law.magnitude * slope
    # g = phi - s h sgn(v/eps):  dg/ds = -phi (s = 1),  dg/deps = h (v/eps) sgn'(v)
    rhs = phi - law.magnitude * (v / eps) * slope * deps
    dphi, _ = jacobian_solve(fop.influence, d, rhs, fop.row_size)
    dy = -_moment_response(op, dphi, n_terms).reshape(mesh.n_nodes, n + system.m)
    return _harmonic_rows(mesh.n_elements, mesh.order, mesh.n_gauss, harmonic) @ dy[:, :n]


def _friction_state(system: PeriodicSystem, mesh: TimeMesh,
                    workspace: FetWorkspace | None) -> tuple[FetOperator, Array]:
    """Operator (with its friction part) of a mesh and the frictionless rubbing rates."""
    op = _operator(system, mesh, workspace)
    y_lin = _linear_response(system, op)
    return op, op.friction.linear_rates(y_lin)


def _width_derivative(v_lin: Array, fop: FrictionOperator, law: FrictionLaw, phi: Array,
                      eps: float, eps_relative: float) -> float:
    """``d eps / d s`` of the fixed point ``eps = eps_relative max|v|`` (``friction._fix_width``).

    With ``J dphi = phi ds - g_eps deps`` (``J`` the Newton Jacobian, ``g_eps = dg/deps``) and
    ``deps = -eps_relative sgn(v_i) H_i . dphi`` at the peak point ``i``.
    """
    h = fop.influence
    v = v_lin - h @ phi
    i = int(np.argmax(np.abs(v)))
    sgn = math.copysign(1.0, v[i])
    slope = law.slope(v, eps)
    g_eps = law.magnitude * (v / eps) * slope
    ab, _ = jacobian_solve(h, law.magnitude * slope, np.column_stack([phi, g_eps]),
                            fop.row_size)
    ha, hb = h[i] @ ab
    return -eps_relative * sgn * ha / (1.0 - eps_relative * sgn * hb)
