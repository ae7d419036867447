"""The friction equations of a periodic solution: Coulomb moments at the Gauss points.

With the linear periodic response condensed onto the rubbing rates at the Gauss points of a time
mesh (:mod:`smartrotor.physics.solve.fet`: ``v = v_lin - H phi``, ``H`` the rates per unit
friction moment), Coulomb friction is the nonlinear problem

    g(phi) = phi - |h_f| sgn_eps(v_lin - H phi) = 0

in the friction moments ``phi`` alone (as many unknowns as Gauss points), with ``sgn_eps`` the
terms' regularised sign law (``tanh(v / eps)`` for the hinge, :mod:`smartrotor.physics.hinge`).
This module solves it: damped Newton iterations condensed onto the points near sticking
(:func:`newton_friction`), continuation in the width ``eps`` down to its fixed point
``eps = eps_relative * max|v|`` (:func:`solve_friction`), one canonical path per set of
equations on a refinement's finer meshes (:func:`solve_canonical`), the exact solution of a joint
stuck for the whole cycle (:func:`locked_moments`), and the switch from an unstable periodic
branch to a stable one (:func:`switch_branch`).  It knows arrays only: ``H`` (dense, or any object
with ``@`` and indexing such as ``fet._Influence``), the rates and the law; the time mesh enters
only as its numbers of elements and Gauss points.  docs/solver.md explains the method and its
measurements.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import lapack

Array = NDArray[np.float64]


class FrictionLaw:
    """The friction terms of a system at the Gauss points: magnitudes and sign laws.

    The unknowns are ordered term by term (``n_gauss`` values each); the laws are the terms' own
    (:class:`~smartrotor.physics.solve.system.FrictionTerm`), evaluated on their slices.
    """

    def __init__(self, terms: tuple, n_points: int) -> None:
        self.terms = terms
        self.n_points = n_points
        self.magnitude = np.repeat([fr.magnitude for fr in terms], n_points)
        self.inverse = 1.0 / self.magnitude
        #: every term has the inverse law ``rate_of_sign`` (for :func:`_predict_moments`)
        self.invertible = all(hasattr(fr, "rate_of_sign") for fr in terms)

    def sign(self, rate: Array, width: float) -> Array:
        """Regularised sign of the rates at every Gauss point of every term."""
        if len(self.terms) == 1:
            return self.terms[0].sign(rate, width)
        k = self.n_points
        return np.concatenate([fr.sign(rate[i * k:(i + 1) * k], width)
                               for i, fr in enumerate(self.terms)])

    def slope(self, rate: Array, width: float) -> Array:
        """Return the derivative of :meth:`sign` with respect to the rates."""
        if len(self.terms) == 1:
            return self.terms[0].sign_slope(rate, width)
        k = self.n_points
        return np.concatenate([fr.sign_slope(rate[i * k:(i + 1) * k], width)
                               for i, fr in enumerate(self.terms)])

    def rate_of_sign(self, sign: Array, width: float) -> Array:
        """Return the rates at which the regularised signs are ``sign`` (|sign| < 1)."""
        if len(self.terms) == 1:
            return self.terms[0].rate_of_sign(sign, width)
        k = self.n_points
        return np.concatenate([fr.rate_of_sign(sign[i * k:(i + 1) * k], width)
                               for i, fr in enumerate(self.terms)])

    def residual(self, v_lin: Array, h: Array, phi: Array,
                 eps: float) -> tuple[Array, Array, float]:
        """Rates ``v``, residual ``g = phi - |h_f| sgn_eps(v)`` and ``max |g| / |h_f|``."""
        v = v_lin - h @ phi
        g = phi - self.magnitude * self.sign(v, eps)
        return v, g, float((np.abs(g) * self.inverse).max())


_FLOOR_TOL = 1e-6   # residual accepted when the line search finds no descent (round-off)
_ROUNDOFF = 1e-11   # residual below which Newton's quadratic convergence has nothing to add
WARM_ITER = 20      # Newton iterations allowed from the last solution of the same equations
#: residual to which a continuation stage on the way is solved: it is only the first guess of the
#: next stage (ten times narrower), and the last stage is converged to round-off, so the stages
#: need not be (on the 100-point sweep: first-mesh iterations 2 228 -> 1 613, same solutions)
_STAGE_TOL = 1e-2


def _peak_rate(v_lin: Array, h: Array, phi: Array) -> float:
    return float(np.max(np.abs(v_lin - h @ phi)))


def solve_friction(v_lin: Array, h: Array, law: FrictionLaw, eps_relative: float,
                    tol: float = 1e-8, max_iter: int = 60,
                    start: tuple[Array, float, float] | None = None,
                    row_size: Array | None = None) -> tuple:
    """Friction at the Gauss points: ``phi = |h_f| sgn(v)``, ``v = v_lin - H phi``.

    The friction moments ``phi`` and the rubbing rates ``v`` at the Gauss points are linked by the
    linear periodic response (``H``: rates per unit friction moment, from the FET operator), so
    the nonlinear problem is only as large as the number of Gauss points.  ``sgn`` is the terms'
    regularised law (``tanh(v / eps)`` for the hinge) and the equations
    ``phi - |h_f| sgn_eps(v_lin - H phi) = 0`` are solved by damped Newton iterations (written in
    ``phi``, which stays bounded where the flap sticks), with continuation: ``eps`` starts at 0.3
    of the frictionless peak rate and shrinks tenfold per stage down to the fixed point
    ``eps = eps_relative * max|v|`` (the peak sliding rate of the solution itself).

    ``start = (phi0, eps0, eps_final)`` warm-starts the iterations at ``eps0`` (e.g. from a
    coarser mesh) and ends them at ``eps_final`` instead (the coarse mesh's width, so that every
    mesh of a refinement solves the same regularised equations); if that fails, the full
    continuation from ``phi = 0`` is run, also down to ``eps_final``.

    Returns
    -------
    phi, eps, converged, iterations, residual, sign
        ``residual`` is the largest ``|g|/|h_f|`` of the last Newton iterate; ``sign`` that of
        the determinant of the Newton Jacobian at the solution (see :func:`switch_branch`).
    """
    if start is not None:
        out = solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter, *start,
                                   row_size=row_size)
        if out[2]:
            return out
        cold = solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter,
                                    np.zeros_like(v_lin), None, start[2], row_size=row_size)
        return cold[:3] + (cold[3] + out[3],) + cold[4:]
    return solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter,
                                np.zeros_like(v_lin), None, row_size=row_size)


def solve_friction_from(v_lin: Array, h: Array, law: FrictionLaw, eps_relative: float,
                         tol: float, max_iter: int, phi: Array, eps: float | None,
                         eps_final: float | None = None,
                         row_size: Array | None = None, stage_tol: float = _STAGE_TOL) -> tuple:
    """Newton iterations with continuation from ``phi`` at width ``eps`` (None: cold start).

    The continuation ends at ``eps_final`` if given, else at the fixed point
    ``eps = eps_relative * max|v|`` (:func:`_fix_width`).  The width shrinks tenfold per stage; a
    stage that fails is retried from the last converged solution with the step in ``log eps``
    halved (down to 1/64 of a decade) before the continuation gives up.  Stages on the way are
    solved to ``stage_tol`` only; without ``eps_final`` the last stage is known only once solved,
    and if it then does not reach ``tol`` the whole continuation is run again with every stage
    solved to ``tol``.
    """
    start = (phi, eps)
    peak = max(float(np.max(np.abs(v_lin))), 1e-300)
    floor = 1e-12 * peak
    iterations = 0
    if eps is None:
        eps = 0.3 * peak
        phi = _next_stage(v_lin, h, law, phi, eps, row_size)
        iterations += law.invertible
    last: tuple[Array, float] | None = None          # last converged (phi, eps)
    while True:
        # a stage on the way is converged to stage_tol only: it is a first guess of the next one
        final = eps_final is not None and eps <= eps_final * (1 + 1e-9)
        trial, converged, its, res, sign = newton_friction(v_lin, h, law, phi, eps,
                                                            tol if final else max(tol, stage_tol),
                                                            max_iter, row_size,
                                                            polish=2 if final else 0)
        iterations += its
        if not converged:
            if last is None or eps >= last[1] * 10 ** (-1 / 64):
                return trial, eps, False, iterations, res, sign
            phi, eps_ok = last
            eps = math.sqrt(eps * eps_ok)             # half the step in log eps
            continue
        phi = trial
        last = (phi, eps)
        if eps_final is not None:
            if final:
                return phi, eps, True, iterations, res, sign
            eps = max(0.1 * eps, eps_final)
            phi = _next_stage(v_lin, h, law, phi, eps, row_size)
            iterations += law.invertible
            continue
        rate = max(_peak_rate(v_lin, h, phi), floor)
        if eps <= eps_relative * rate * (1 + 1e-6) or rate <= 10 * floor:
            if res > _ROUNDOFF:                       # the last stage: to round-off
                phi, ok, more, res, sign = newton_friction(v_lin, h, law, phi, eps, tol,
                                                            max_iter, row_size, sign)
                iterations += more
                if not ok and stage_tol > tol:
                    # solved to stage_tol on the way, it does not reach tol from there
                    out = solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter,
                                               *start, eps_final, row_size, stage_tol=tol)
                    return out[:3] + (iterations + out[3],) + out[4:]
                if not ok:
                    return phi, eps, False, iterations, res, sign
            out = _fix_width(v_lin, h, law, phi, eps, eps_relative, tol, max_iter, row_size,
                             (res, sign))
            return out[:3] + (iterations + out[3],) + out[4:]
        eps = max(min(0.1 * eps, 0.3 * rate), eps_relative * rate)
        phi = _next_stage(v_lin, h, law, phi, eps, row_size)
        iterations += law.invertible


def _next_stage(v_lin: Array, h: Array, law: FrictionLaw, phi: Array, eps: float,
                row_size: Array | None) -> Array:
    """First guess of a continuation stage at width ``eps`` from the last stage's moments."""
    if not law.invertible:
        return phi
    if row_size is None:
        row_size = np.max(np.abs(np.asarray(h)), axis=1)
    return _predict_moments(v_lin, h, law, phi, eps, row_size)


def _fix_width(v_lin: Array, h: Array, law: FrictionLaw, phi: Array, eps: float,
               eps_relative: float, tol: float, max_iter: int, row_size: Array | None,
               state: tuple[float, int] | None = None) -> tuple:
    """Solve at the width ``eps = eps_relative * max|v|`` of the solution itself (fixed point).

    The width is a property of the equations, not of the path to them: whatever the start (a
    cold continuation, the previous point of a sweep), the same width and the same solution are
    reached, to round-off.  The peak sliding rate changes little with the width, so the
    iteration ``eps <- eps_relative * max|v(eps)|`` contracts; from its second step on, secant
    steps on ``eps_relative * max|v(eps)| - eps`` are taken instead.  Converged when the
    width changes by less than 1e-9 of itself (the solution moves by ~1e-3 of that).  ``phi``
    must be converged at ``eps``; ``state`` is its ``(residual, sign)`` if known.
    """
    peak = max(float(np.max(np.abs(v_lin))), 1e-300)
    iterations = 0
    res, sign = state if state is not None else (0.0, 0)
    previous = None                                   # (eps, f(eps)) of the last iterate
    for _ in range(12):
        rate = _peak_rate(v_lin, h, phi)
        if rate <= 1e-11 * peak:                       # stuck to round-off: nothing to fix
            break
        target = eps_relative * rate
        if abs(target - eps) <= 1e-9 * target:   # the solution moves ~1e-3 of that
            break
        f = target - eps
        if previous is not None and previous[1] != f:
            # secant on f(eps) = eps_relative max|v(eps)| - eps (the plain iteration contracts
            # linearly; the secant step reaches the fixed point in one or two more solves)
            secant = eps - f * (eps - previous[0]) / (f - previous[1])
            if 0.5 * target < secant < 2.0 * target:
                target = secant
        previous = (eps, f)
        trial, converged, its, res, sign = newton_friction(v_lin, h, law, phi, target, tol,
                                                            max_iter, row_size)
        iterations += its
        if not converged:
            return trial, target, False, iterations, res, sign
        phi, eps = trial, target
    if sign == 0:
        v = v_lin - h @ phi
        sign = _jacobian_sign(h, law.magnitude * law.slope(v, eps), row_size)
    return phi, eps, True, iterations, res, sign


def newton_friction(v_lin: Array, h: Array, law: FrictionLaw, phi: Array, eps: float,
                     tol: float, max_iter: int, row_size: Array | None = None,
                     sign: int = 0, polish: int = 2) -> tuple[Array, bool, int, float, int]:
    """Damped Newton iterations for ``g(phi) = phi - |h_f| sgn_eps(v_lin - H phi) = 0``.

    Written in ``phi``, which stays bounded where the flap sticks; converged when
    ``max |g| / |h_f| < tol``.  The step length is halved until that norm decreases; if it
    cannot decrease at all (round-off), a residual below ``_FLOOR_TOL`` is accepted.  Once
    converged, up to two full steps more are taken while they reduce the residual (quadratic
    convergence: from ``tol`` to round-off), so that solutions reached from different first
    guesses agree to round-off, not to ``tol`` (``polish`` steps at most; 0 for a first guess of
    other equations).  The polishing steps reuse the factorisation of the last step.

    Returns
    -------
    phi, converged, iterations, residual, sign
        ``sign``: of the determinant of the Jacobian ``I + diag(|h_f| sgn') H`` at (the last
        iterate before) ``phi``, from the factorisation of the last step (+1, -1, or 0 when
        singular); the ``sign`` given is returned when no step is taken (the sign at ``phi``
        if known).
    """
    if row_size is None:
        row_size = np.max(np.abs(np.asarray(h)), axis=1)
    magnitude = law.magnitude
    v, g, res = law.residual(v_lin, h, phi, eps)
    iterations = 0
    factors = None
    blocks = _BlockCache()
    while True:
        converged = res < tol
        if converged and (res <= _ROUNDOFF or polish == 0):
            break
        if iterations >= max_iter:
            break
        if converged and factors is not None:
            # polishing on the last factorisation (a chord step: the Jacobian has moved by
            # O(tol) since, so each step still gains ~8 digits; the root is the residual's)
            step = _factor_solve(factors, h, -g)
        else:
            factors = _factorise(h, magnitude * law.slope(v, eps), row_size, blocks)
            step, sign = _factor_solve(factors, h, -g), factors.sign
        iterations += 1
        if converged:                           # polishing: full steps while they help
            polish -= 1
            vt, gt, rt = law.residual(v_lin, h, phi + step, eps)
            if not rt < 0.5 * res:              # round-off: the step adds nothing
                break
            phi, v, g, res = phi + step, vt, gt, rt
            continue
        t = 1.0
        while True:
            trial = phi + t * step
            vt, gt, rt = law.residual(v_lin, h, trial, eps)
            if rt < res * (1 - 1e-4 * t):
                break
            if t < 1e-8:
                # no descent left: round-off floor of the residual (the steep law where the
                # flap sticks amplifies rounding in v by |h_f|/eps); accepted below _FLOOR_TOL
                return phi, res < _FLOOR_TOL, iterations, res, sign
            t *= 0.5
        phi, v, g, res = trial, vt, gt, rt
    if sign == 0 and res < tol:
        sign = _jacobian_sign(h, magnitude * law.slope(v, eps), row_size)
    return phi, res < tol, iterations, res, sign


def _active(d: Array, row_size: Array) -> Array:
    """Points whose Jacobian rows differ from the identity by more than round-off."""
    return d * row_size >= 1e-15


class _BlockCache:
    """The last block ``H[a][:, a]`` gathered for one ``H`` (the iterations of one Newton solve).

    Consecutive Newton iterations mostly keep the set of active points (on the 100-point sweep
    of ``benchmarks/``: two thirds of the factorisations, three quarters on the finest meshes);
    copying the block kept is cheaper than gathering it again from the whole of ``H``.
    """

    __slots__ = ("active", "block")

    def __init__(self) -> None:
        self.active: Array | None = None
        self.block: Array | None = None


def _condensed(h: Array, d: Array, row_size: Array,
               cache: _BlockCache | None = None) -> tuple[Array, Array, Array | None]:
    """Active points, inactive points and the Jacobian block of the active ones."""
    active = _active(d, row_size)
    a = np.flatnonzero(active)
    if not a.size:
        return a, a, None
    if a.size == active.size:
        f = a[:0]
        jac = np.asarray(h) * d[:, None]
    else:
        f = np.flatnonzero(~active)
        if cache is not None and cache.active is not None and np.array_equal(cache.active, a):
            jac = cache.block.copy()
        else:
            jac = np.asarray(h)[a][:, a]         # rows, then columns: cheaper than h[ix]
            if cache is not None:
                cache.active, cache.block = a, jac.copy()
        jac *= d[a][:, None]
    diagonal = _indices(a.size)
    jac[diagonal, diagonal] += 1.0              # (jac may be stored by columns)
    return a, f, jac


@lru_cache(maxsize=64)
def _indices(n: int) -> Array:
    """``0, 1, ..., n - 1`` (int32): diagonal indices, and LAPACK's pivots of no row exchange."""
    return np.arange(n, dtype=np.int32)


def _lu(jac: Array) -> tuple[Array, Array, int, int]:
    """LU factors of a square matrix, in place, and the sign of its determinant (0: singular).

    ``jac`` is overwritten.  LAPACK works on arrays stored by columns: one stored by rows is
    factorised as its transpose (the same determinant), saving the copy; the last value returned
    is ``trans`` for ``dgetrs`` (1: the factors are those of ``jac.T``).
    """
    trans = 0 if jac.flags.f_contiguous else 1
    lu, piv, info = lapack.dgetrf(jac if trans == 0 else jac.T, overwrite_a=True)
    if info > 0:
        return lu, piv, 0, trans
    swaps = int(np.count_nonzero(piv != _indices(len(piv))))
    sign = -1 if (swaps + int(np.count_nonzero(lu.diagonal() < 0))) % 2 else 1
    return lu, piv, sign, trans


@dataclass(frozen=True)
class _Factors:
    """``I + diag(d) H`` condensed onto its active points, factorised (:func:`_factorise`)."""

    active: Array
    inactive: Array
    d: Array
    jac: Array | None           # the condensed block if singular (else None)
    lu: Array | None            # (None: no active point)
    piv: Array | None
    sign: int                   # of the determinant (0: singular, solved by least squares)
    trans: int = 0              # the factors are those of the block's transpose (1)


def _factorise(h: Array, d: Array, row_size: Array,
               cache: _BlockCache | None = None) -> _Factors:
    """Condense ``I + diag(d) H`` onto the points that are near sticking and factorise it.

    Where the joint slides fast, the law is saturated and ``d = |h_f| sgn_eps'(v)`` (for
    ``tanh``: ``|h_f| sech^2(v/eps)/eps``) vanishes (below 1e-300 for ``|v| > 350 eps``); those
    rows are the identity to round-off (``d_i max|H_i| < 1e-15``) and are eliminated, so the
    dense solve has only the size of the set of points near a stick or a reversal (a few per
    cent of the cycle on a sliding flap).  The determinant of the Jacobian is that of the
    condensed block (the other rows are the identity), so its sign comes with the factors.
    """
    a, f, jac = _condensed(h, d, row_size, cache)
    if jac is None:
        return _Factors(a, f, d, None, None, None, 1)
    lu, piv, sign, trans = _lu(jac)
    if sign == 0:                               # singular: the block again, for least squares
        jac = _condensed(h, d, row_size)[2]
        return _Factors(a, f, d, jac, lu, piv, 0, trans)
    return _Factors(a, f, d, None, lu, piv, sign, trans)


def _factor_solve(fac: _Factors, h: Array, rhs: Array) -> Array:
    """Solve ``(I + diag(d) H) x = rhs`` with the factors of :func:`_factorise`."""
    x = np.array(rhs, dtype=float)
    if fac.lu is None:
        return x
    a, f, d = fac.active, fac.inactive, fac.d
    if f.size:
        da = d[a] if x.ndim == 1 else d[a][:, None]
        if x.ndim == 1:
            # the whole product with the inactive values (by FFT on an _Influence): cheaper
            # than gathering the (a, f) block of H for one product
            xf = x.copy()
            xf[a] = 0.0
            hx = (h @ xf)[a]
        else:
            hx = h[a[:, None], f] @ x[f]
        r = rhs[a] - da * hx
    else:
        r = x
    if fac.sign == 0:
        x[a] = np.linalg.lstsq(fac.jac, r, rcond=None)[0]
    else:
        x[a] = lapack.dgetrs(fac.lu, fac.piv, r, trans=fac.trans)[0]
    return x


def jacobian_solve(h: Array, d: Array, rhs: Array, row_size: Array) -> tuple[Array, int]:
    """Solve ``(I + diag(d) H) x = rhs`` (:func:`_factorise`); the sign of its determinant."""
    fac = _factorise(h, d, row_size)
    return _factor_solve(fac, h, rhs), fac.sign


def _jacobian_sign(h: Array, d: Array, row_size: Array | None) -> int:
    """Sign of ``det(I + diag(d) H)`` from the factors of its condensed block."""
    if row_size is None:
        row_size = np.max(np.abs(np.asarray(h)), axis=1)
    return _factorise(h, d, row_size).sign


def locked_factors(h: Array, n_terms: int, n_elements: int, n_gauss: int) -> tuple:
    """Pseudo-inverse of H block by block over the cell frequencies; ``sum_j |H_ij|`` per term.

    ``n_elements`` and ``n_gauss``: the uniform time mesh of the friction unknowns (ordered term,
    element, Gauss point).
    """
    ne, ng = n_elements, n_gauss
    idx = _element_unknowns(n_terms, ne, ng)
    blocks = h[idx[:, :, None], idx[0][None, None, :]]              # C_d = H[elem d, elem 0]
    dense = np.abs(np.asarray(h))
    row_sums = np.stack([dense[:, k * ne * ng:(k + 1) * ne * ng].sum(axis=1)
                         for k in range(n_terms)], axis=1)           # (unknowns, terms)
    return idx, _block_pinv(blocks), row_sums


def locked_factors_circulant(h0: Array, n_terms: int, n_elements: int, n_gauss: int) -> tuple:
    """:func:`locked_factors` of a block-circulant H from its element-0 columns ``h0``.

    ``h0`` (unknowns x ``n_terms * n_gauss``): the columns of H for the unknowns of element 0,
    ``H[(k, e, g), (k', e', g')] = h0[(k, e - e', g), (k', g')]``.  The blocks ``C_d`` are
    ``h0``'s rows of element ``d`` (the same values as gathered from H), and each row's sum of
    ``|H_ij|`` over a term's columns is the sum over all shifts, the same for every element:
    O(unknowns x n_terms n_gauss) work instead of O(unknowns^2) (row sums equal to round-off).
    """
    ne, ng = n_elements, n_gauss
    w = n_terms * ng
    shifted = h0.reshape(n_terms, ne, ng, w)                         # (k, d, g, k' g')
    blocks = shifted.transpose(1, 0, 2, 3).reshape(ne, w, w)        # C_d = H[elem d, elem 0]
    sums = np.abs(shifted).reshape(n_terms, ne, ng, n_terms, ng).sum(axis=(1, 4))  # (k, g, k')
    row_sums = np.broadcast_to(sums[:, None], (n_terms, ne, ng, n_terms)).reshape(-1, n_terms)
    return _element_unknowns(n_terms, ne, ng), _block_pinv(blocks), row_sums.copy()


def _element_unknowns(n_terms: int, ne: int, ng: int) -> Array:
    """Return the indices of the friction unknowns of each element, (element, term * gauss)."""
    return (np.arange(n_terms)[None, :, None] * ne * ng + np.arange(ne)[:, None, None] * ng
            + np.arange(ng)[None, None, :]).reshape(ne, -1)


def _block_pinv(blocks: Array) -> Array:
    """Pseudo-inverses of the cell-frequency blocks of a block-circulant H (column blocks C_d)."""
    u, sv, vh = np.linalg.svd(np.fft.rfft(blocks, axis=0))
    keep = sv > 1e-10 * max(float(sv.max()), 1e-300)      # drop the null directions
    inv_sv = np.where(keep, 1.0 / np.where(keep, sv, 1.0), 0.0)
    return np.einsum("kba,kb,kcb->kac", vh.conj(), inv_sv, u.conj())


def locked_moments(v_lin: Array, h: Array, magnitude: Array, n_terms: int, n_elements: int,
                   n_gauss: int, factors: tuple | None = None) -> Array | None:
    """Friction moments that hold every rubbing coordinate still, if friction can.

    With the rubbing rates zero at every Gauss point, ``H phi = v_lin``.  H is singular: a
    moment constant in time gives no rate (it only shifts the static position, which a stuck
    joint leaves indeterminate), and a pattern alternating between the Gauss points has no
    generalised load on the polynomial basis.  H is block circulant over the elements (time
    invariance on a uniform mesh), so the minimum-norm solution is found frequency by frequency
    with pseudo-inverses of ``n_terms * n_gauss`` square blocks (``factors``, from
    :func:`locked_factors`, depend on H only); if its moments are within the Coulomb limit
    everywhere (after centring the indeterminate mean within the limits), the joint sticks for
    the whole cycle and that is the exact solution (the regularised iterations would need
    ``eps`` to shrink with the vanishing sliding rate and stall on round-off).  None if the
    joint must slide somewhere.
    """
    ne, ng = n_elements, n_gauss
    if v_lin.size != n_terms * ne * ng:
        return None
    idx, pinv, row_sums = (locked_factors(h, n_terms, ne, ng) if factors is None
                           else factors)
    if np.any(np.abs(v_lin) >= row_sums @ magnitude.reshape(n_terms, -1)[:, 0]):
        return None      # |H_i phi| <= sum_j |H_ij| |h_f,j|: these rates cannot be held
    v_hat = np.fft.rfft(v_lin[idx], axis=0)
    phi = np.empty_like(v_lin)
    phi[idx] = np.fft.irfft((pinv @ v_hat[:, :, None])[:, :, 0], n=ne, axis=0)
    rows = phi.reshape(n_terms, -1)
    rows = rows - 0.5 * (rows.max(axis=1) + rows.min(axis=1))[:, None]
    if not bool(np.all(np.abs(rows.ravel()) < magnitude)):
        return None
    # v_lin must lie in the range of H (checked after the cheap test above)
    if np.max(np.abs(h @ phi - v_lin)) > 1e-8 * max(float(np.max(np.abs(v_lin))), 1e-300):
        return None
    return rows.ravel()


def _friction_jacobian(v_lin: Array, h: Array, law: FrictionLaw, phi: Array,
                       eps: float) -> Array:
    """Jacobian of ``g(phi) = phi - |h_f| sgn_eps(v_lin - H phi)``."""
    jac = np.asarray(h) * (law.magnitude * law.slope(v_lin - h @ phi, eps))[:, None]
    jac[np.diag_indices_from(jac)] += 1.0
    return jac


def switch_branch(v_lin: Array, h: Array, law: FrictionLaw, phi: Array, eps: float,
                   eps_relative: float, tol: float = 1e-8, max_iter: int = 60,
                   row_size: Array | None = None) -> tuple[tuple | None, bool]:
    """Leave an unstable periodic solution for a stable one (branch switching).

    The continuation in ``eps`` starts where friction is a weak viscous damper and the periodic
    solution is that of the (stable) linear system, with ``det g' > 0``.  A real Floquet multiplier
    of the periodic orbit crossing +1 makes the periodic problem singular, so ``det g'`` changes
    sign: ``sign det g' = (-1)^(number of real multipliers > 1)``.  This happens when the
    stick-slip of a pure-sine, half-wave-symmetric response parametrically excites a lightly
    damped mode near twice the drive frequency: the symmetric solution (odd harmonics only)
    becomes unstable and the response observed (by time marching, on a rig) carries even
    harmonics and a mean.  The symmetric solution is then perturbed along the eigenvector of the
    negative eigenvalue, both ways and at three sizes, and Newton iterations started from there;
    the first converged solution with ``det g' > 0`` is returned.  Called only when the sign
    from the Newton factorisation is not positive.

    Returns
    -------
    out, stable
        ``out`` is the ``solve_friction_from`` result of the stable branch, or None if no
        stable branch was found (``stable`` False).
    """
    jac = _friction_jacobian(v_lin, h, law, phi, eps)
    w, vecs = np.linalg.eig(jac)
    candidates = [i for i in np.argsort(np.abs(w))       # nearest the crossing first
                  if w[i].real < 0 and abs(w[i].imag) <= 1e-9 * abs(w[i])]
    for i in candidates:
        e = vecs[:, i].real
        e = e / np.max(np.abs(e))
        for size in (0.5, 1.0, 2.0):
            for direction in (1.0, -1.0):
                start = phi + direction * size * law.magnitude * e
                out = solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter,
                                           start, eps, eps, row_size=row_size)
                if out[2] and out[5] > 0:
                    return out, True
    return None, False


#: ``|phi| / |h_f|`` below which a coarser mesh's joint is taken to hold (:func:`_predict_moments`)
_HOLDING = 0.999


def _predict_moments(v_lin: Array, h: Array, law: FrictionLaw, phi: Array, eps: float,
                     row_size: Array) -> Array:
    """One Newton step from a coarser mesh's moments, in the inverse form where the joint holds.

    Interpolated from the coarser mesh, the moments are a close first guess both where the joint
    slides (the Coulomb limit) and where it holds (the holding moment) — but the rates they give
    where it holds are tens to hundreds of widths off (the width is a thousandth of the peak
    rate), where the regularised law is saturated and the Newton step of the direct form
    ``g = phi - |h_f| sgn(v)`` sees no slope.  Where ``|phi| < 0.999 |h_f|`` this step is taken
    on the inverse form of the same equation, ``v - sgn^-1(phi / |h_f|) = 0`` (the same root),
    linearised at the moment held: the row ``(I + diag(d) H) dphi = d (v - sgn^-1(phi/|h_f|))``
    with ``d = |h_f| sgn'(sgn^-1(phi/|h_f|))``; elsewhere the row of the direct Newton step.  The
    Newton iterations of the direct form then start from its result at the mesh's width.
    On the 100-point friction sweep of ``benchmarks/`` the finer meshes took 4 324 Newton
    iterations by the continuation from three times the width and take 2 251 this way (the steps
    of this function counted), reaching the same solutions (predictions equal to 1.1e-11).
    """
    s = phi * law.inverse
    hold = np.abs(s) < _HOLDING
    v = v_lin - h @ phi
    d = law.magnitude * law.slope(v, eps)
    rhs = law.magnitude * law.sign(v, eps) - phi
    if hold.any():
        rate = law.rate_of_sign(np.where(hold, s, 0.0), eps)
        d_hold = law.magnitude * law.slope(rate, eps)
        d = np.where(hold, d_hold, d)
        rhs = np.where(hold, d_hold * (v - rate), rhs)
    return phi + jacobian_solve(h, d, rhs, row_size)[0]


def solve_canonical(v_lin: Array, h: Array, law: FrictionLaw, eps_relative: float,
                     width: float | None, coarse: Callable | None, row_size: Array,
                     tol: float = 1e-8, max_iter: int = 60) -> tuple:
    """Friction moments at the width ``width`` (None: the fixed point), by one fixed path.

    On the first mesh (``width`` None) the continuation from ``phi = 0``; on a finer one the
    coarser mesh's moments of this point, interpolated in time (``coarse()``), one step of
    :func:`_predict_moments` and Newton iterations at the width; if they fail, the continuation
    from the interpolated moments at three times the width, and the cold continuation if that
    fails too.  The path depends on the
    equations only — never on what was solved before — because the periodic problem with
    friction can have several solutions (Froude hover 3/rev at mu = 0.045-0.05: started from a
    neighbouring mu's solution, Newton iterations reach a stable 8-element solution whose peak
    rate, and hence width, differs by 18 %), and which one a start reaches is not a property of
    the equations.
    """
    if width is None:
        return solve_friction(v_lin, h, law, eps_relative, tol, max_iter, None, row_size)
    if coarse is not None:
        phi0 = coarse()
        its = 0
        if law.invertible:
            first = _predict_moments(v_lin, h, law, phi0, width, row_size)
            phi, converged, its, res, sign = newton_friction(v_lin, h, law, first, width, tol,
                                                              WARM_ITER, row_size)
            its += 1
            if converged:
                return phi, width, True, its, res, sign
        out = solve_friction(v_lin, h, law, eps_relative, tol, max_iter,
                              (phi0, 3 * width, width), row_size)
        return out[:3] + (out[3] + its,) + out[4:]
    return solve_friction_from(v_lin, h, law, eps_relative, tol, max_iter,
                                np.zeros_like(v_lin), None, width, row_size=row_size)
