"""μ from forced responses: the coupled model's flap amplitudes fitted to the measured ones.

The coefficient that makes the model's first-harmonic flap amplitude match the measured ones
(relative residuals), by Gauss–Newton in ln μ with the slope ∂A/∂μ of every point
(:func:`amplitude_and_slope`): a coarse time mesh first, then the mesh the prediction itself
uses.  The 95 % interval is the profile likelihood's (F test on the residual sum of squares, the
noise estimated from the residuals); where the profile does not close within :data:`MU_RANGE`
the parameter is not identifiable.  Points with ``|d ln A / d ln μ|`` below
:data:`SENSITIVITY_THRESHOLD` carry no information on μ and are left out (and listed).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import special

from smartrotor.config import Rotor
from smartrotor.errors import InputError, SmartrotorError
from smartrotor.fileio import csv_number
from smartrotor.physics._blas import single_threaded
from smartrotor.physics.condition import Overrides, operating_point
from smartrotor.physics.coupled import CoupledModel
from smartrotor.physics.model import ModelCache
from smartrotor.physics.solve.fet import (
    PeriodicSolution,
    magnitude_sensitivity,
    solve_fet,
    solve_periodic,
)
from smartrotor.pipeline.identify.tables import CONFIDENCE, METHODS, row_flag
from smartrotor.pipeline.points import conditions

#: points with |d ln A / d ln μ| below this carry no information on μ: a 0.1 % amplitude error
#: would move μ by more than 5 %; they are left out of the fit and listed
SENSITIVITY_THRESHOLD = 0.02
#: search range of μ [-]; a profile that does not close inside it means "not identifiable"
MU_RANGE = (1e-3, 1.0)
#: time elements of the coarse mesh the μ search starts on (the fine mesh is the prediction's)
COARSE_ELEMENTS = 16
#: relative step of the finite-difference slope ∂A/∂μ (until the FET sensitivity replaces it)
SLOPE_STEP = 5e-3


def _solve(model: CoupledModel, n_elements: int | None, order: int,
           warm_start: PeriodicSolution | None) -> PeriodicSolution:
    """FET solution of a model: on ``n_elements`` (warm-started), or refined as predict does."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        if n_elements is None:
            return solve_periodic(model.system, model.rotor.analysis.n_time_elements, order,
                                  workspace=model.workspace.fet)
        sol = solve_fet(model.system, n_elements, order, warm_start=warm_start,
                        workspace=model.workspace.fet)
        if not sol.converged and warm_start is not None:
            sol = solve_fet(model.system, n_elements, order, workspace=model.workspace.fet)
        return sol


def _amplitude(model: CoupledModel, sol: PeriodicSolution) -> float:
    return float(abs(model.delta_row @ sol.harmonic("q", 1))) if sol.converged else math.nan


def amplitude_and_slope(model: CoupledModel, mu: float, n_elements: int | None = None,
                        warm_start: PeriodicSolution | None = None, slope: bool = True,
                        step: float = SLOPE_STEP) -> tuple[float, float, PeriodicSolution]:
    """First-harmonic flap amplitude at a friction coefficient, and its slope ∂A/∂μ.

    The one place the identification touches the solver.  The slope is the implicit-
    differentiation sensitivity of the converged FET friction solution to a scale ``s`` of the
    friction magnitude (:func:`smartrotor.physics.solve.fet.magnitude_sensitivity`: one more
    solve with the Newton Jacobian), with ``∂A/∂μ = (∂A/∂s) / μ`` since the hinge moment is
    linear in μ (eq. 27).  Where the sensitivity cannot be formed (a solution it does not
    accept), a second FET solution at ``μ (1 + step)`` on the same mesh gives it by difference.

    Parameters
    ----------
    model : CoupledModel
        The test point's model (any friction coefficient: :meth:`CoupledModel.with_friction`
        sets it; the matrices and the FET workspace are shared).
    mu : float
        Friction coefficient [-] (> 0).
    n_elements : int, optional
        Time elements; None refines the mesh as :func:`smartrotor.predict` does.
    warm_start : PeriodicSolution, optional
        A solution of the same model (other μ) to start the friction iterations from.
    slope : bool
        Compute ∂A/∂μ (else NaN).
    step : float
        Relative step of the fallback difference [-].

    Returns
    -------
    amplitude : float
        |δ₁| [rad]; NaN if the solution did not converge.
    slope : float
        ∂|δ₁|/∂μ [rad].
    solution : PeriodicSolution
        The solution at ``mu`` (to warm-start the next call; its mesh is the one used).
    """
    order = model.rotor.analysis.time_element_order
    m = model.with_friction(mu)
    sol = _solve(m, n_elements, order, warm_start)
    amp = _amplitude(m, sol)
    if not slope or not math.isfinite(amp):
        return amp, math.nan, sol
    if amp == 0.0:
        return amp, 0.0, sol            # no motion (no drive): none at any mu
    try:
        dc = magnitude_sensitivity(m.system, sol, m.workspace.fet)
        c = m.delta_row @ sol.harmonic("q", 1)
        return amp, float(np.real(np.conj(c) * (m.delta_row @ dc))) / amp / mu, sol
    except InputError:
        pass
    m2 = model.with_friction(mu * (1.0 + step))
    sol2 = _solve(m2, sol.mesh.n_elements, order, sol)
    amp2 = _amplitude(m2, sol2)
    return amp, (amp2 - amp) / (mu * step), sol


class FlapResponse:
    """Flap amplitude of one test point against μ, with warm starts between calls.

    Keeps the last solution per time mesh (the next μ starts from it) and the fine mesh the
    prediction's refinement chose (:meth:`choose_mesh`).

    Parameters
    ----------
    model : CoupledModel
        The test point's assembled model.
    """

    def __init__(self, model: CoupledModel) -> None:
        self.model = model
        self.fine_elements: int | None = None
        self._last: dict[int, PeriodicSolution] = {}
        self.solves = 0

    def _call(self, mu: float, elements: int | None, slope: bool) -> tuple[float, float]:
        warm = self._last.get(elements) if elements is not None else None
        amp, dadmu, sol = amplitude_and_slope(self.model, mu, elements, warm, slope)
        self.solves += 2 if slope and math.isfinite(amp) else 1
        if sol.converged:
            self._last[sol.mesh.n_elements] = sol
        return amp, dadmu

    def choose_mesh(self, mu: float, slope: bool = True) -> tuple[float, float]:
        """Amplitude [rad] (and slope) at ``mu`` on the mesh the prediction's refinement picks."""
        order = self.model.rotor.analysis.time_element_order
        m = self.model.with_friction(mu)
        sol = _solve(m, None, order, None)
        self.solves += 1
        self.fine_elements = sol.mesh.n_elements
        if sol.converged:
            self._last[self.fine_elements] = sol
        amp = _amplitude(m, sol)
        if not slope or not math.isfinite(amp):
            return amp, math.nan
        return self._call(mu, self.fine_elements, True)

    def amplitude(self, mu: float, coarse: bool = False) -> float:
        """Amplitude [rad] at ``mu`` on the coarse or the fine mesh."""
        return self._call(mu, COARSE_ELEMENTS if coarse else self.fine_elements, False)[0]

    def amplitude_and_slope(self, mu: float, coarse: bool = False) -> tuple[float, float]:
        """Amplitude [rad] and ∂A/∂μ [rad] at ``mu`` on the coarse or the fine mesh."""
        return self._call(mu, COARSE_ELEMENTS if coarse else self.fine_elements, True)



@dataclass
class TestPoint:
    """A response test point as the μ fit sees it.

    Attributes
    ----------
    row : mapping
        Its row of ``test_points.csv``.
    run_id : str
    kw : dict
        Model inputs (:func:`smartrotor.pipeline.points.conditions`), bearing resolved.
    measured : float
        Measured first-harmonic flap amplitude [rad].
    bearing : bool
    exclusion : str
        Why it is not in the fit ("" if it is).
    response : FlapResponse or None
    """

    __test__ = False    # not a pytest class

    row: Mapping[str, Any]
    run_id: str
    kw: dict[str, Any]
    measured: float
    bearing: bool
    exclusion: str = ""
    response: FlapResponse | None = None
    sensitivity: float = math.nan
    sensitivity_zeta: float = math.nan
    model_amplitude: float = math.nan


def select_points(rotor: Rotor, rows: Sequence[Mapping[str, Any]],
                  facility: str) -> list[TestPoint]:
    """Every response row as a :class:`TestPoint`, with the reason it cannot be used if so.

    Rows are excluded (and keep their reason) when their record did not pass (``status`` not
    ok), when ``usable_for_identification`` is false (its ``exclusion_reason`` is quoted), at
    0 rpm (no friction: the hinge load is centrifugal) or without drive (``voltage_rms`` 0),
    without a measured flap amplitude, or when the model cannot take their conditions.
    """
    out = []
    default_bearing = rotor.friction.bearing_installed
    for row in rows:
        run_id = str(row.get("run_id") or "")
        bearing = row_flag(row, "bearing")
        point = TestPoint(row=row, run_id=run_id, kw={}, measured=math.nan,
                          bearing=default_bearing if bearing is None else bearing)
        status = (row.get("status") or "ok").strip()
        usable = row_flag(row, "usable_for_identification")
        amp = csv_number(row, "flap_amplitude_deg")
        if status != "ok":
            point.exclusion = f"record {status}: {row.get('error') or 'no detail'}"
        elif usable is False:
            point.exclusion = ("flagged unusable for identification: "
                               f"{row.get('exclusion_reason') or 'no reason given'}")
        elif amp is None or amp <= 0:
            point.exclusion = "no measured flap amplitude"
        else:
            try:
                kw = conditions(row, facility)
            except InputError as exc:
                point.exclusion = f"conditions: {exc}"
            else:
                kw["bearing"] = point.bearing
                point.kw = kw
                point.measured = math.radians(amp)
                if kw["rpm"] <= 0:
                    point.exclusion = "0 rpm: no hinge friction (the normal force is centrifugal)"
                elif not kw.get("voltage_rms", 1.0) > 0:
                    point.exclusion = "voltage_rms 0: no drive, no information on mu"
        out.append(point)
    return out


@dataclass
class MuFit:
    """Outcome of the μ fit of one bearing group (a row of ``identified.csv``)."""

    parameter: str
    value: float = math.nan
    ci_low: float = math.nan
    ci_high: float = math.nan
    n: int = 0
    status: str = "ok"
    identifiable: bool = False
    reason: str = ""
    details: str = ""
    points: list[TestPoint] = field(default_factory=list)
    evaluations: int = 0

    def row(self, campaign: str) -> dict[str, Any]:
        """Return the row of ``identified.csv``."""
        return {"campaign": campaign, "parameter": self.parameter, "value": self.value,
                "ci_low": self.ci_low, "ci_high": self.ci_high,
                "method": METHODS["forced_response"], "n": self.n, "status": self.status,
                "identifiable": self.identifiable, "reason": self.reason,
                "details": self.details}


def _residuals(points: Sequence[TestPoint], amps: Sequence[float]) -> np.ndarray:
    return np.array([a / p.measured - 1.0 for p, a in zip(points, amps, strict=True)])


def _ssr(r: np.ndarray) -> float:
    return float(np.sum(r**2)) if r.size and np.all(np.isfinite(r)) else math.inf


class _Group:
    """The sensitive points of a group and their evaluation at trial μ (fine or coarse)."""

    def __init__(self, points: Sequence[TestPoint]) -> None:
        self.points = list(points)

    def residuals(self, mu: float, coarse: bool = False) -> np.ndarray:
        return _residuals(self.points, [p.response.amplitude(mu, coarse) for p in self.points])

    def residuals_and_jacobian(self, mu: float, coarse: bool = False
                               ) -> tuple[np.ndarray, np.ndarray]:
        """Residuals and ∂r/∂ln μ."""
        res = [p.response.amplitude_and_slope(mu, coarse) for p in self.points]
        r = _residuals(self.points, [a for a, _ in res])
        jac = np.array([mu * s / p.measured for p, (_, s) in zip(self.points, res, strict=True)])
        return r, jac


def _gauss_newton(group: _Group, theta: float, coarse: bool, tol: float, max_iter: int,
                  bounds: tuple[float, float], first: tuple[np.ndarray, np.ndarray] | None = None,
                  secant_only: bool = False) -> tuple[float, np.ndarray, np.ndarray, int]:
    """Minimise Σ r² over θ = ln μ by Gauss–Newton steps within ``bounds``.

    The slope ∂r/∂θ comes from :func:`amplitude_and_slope` after a large step and from the
    secant between the last two iterates after a small one (no extra solution; after every
    step with ``secant_only``, as the coarse search does).  A step that increases Σ r² is
    halved.  Returns θ, the residuals and ∂r/∂θ there, and the iterations.
    """
    r, jac = first if first is not None else group.residuals_and_jacobian(math.exp(theta),
                                                                          coarse)
    lo, hi = bounds
    for it in range(1, max_iter + 1):
        info = float(jac @ jac)
        if not (info > 0 and np.all(np.isfinite(r)) and np.all(np.isfinite(jac))):
            return theta, r, jac, it
        limit = 1.4 if secant_only else 0.7       # a factor 4 (coarse) or 2 per step
        step = max(min(-float(jac @ r) / info, limit), -limit)
        new = min(max(theta + step, lo), hi)
        if abs(new - theta) < tol:
            return theta, r, jac, it
        ssr0 = _ssr(r)
        for _ in range(6):
            small = secant_only or abs(new - theta) < 0.05
            if small:
                r_new, j_new = group.residuals(math.exp(new), coarse), None
            else:
                r_new, j_new = group.residuals_and_jacobian(math.exp(new), coarse)
            if _ssr(r_new) <= ssr0 * (1 + 1e-12):
                break
            new = theta + 0.5 * (new - theta)
        else:
            return theta, r, jac, it
        if j_new is None:
            j_new = (r_new - r) / (new - theta)       # secant slope
            if secant_only and not np.all(np.isfinite(j_new)):
                j_new = jac
        theta, r, jac = new, r_new, j_new
    return theta, r, jac, max_iter


def _profile_bound(group: _Group, theta_hat: float, ssr_min: float, crit: float, info: float,
                   side: int, bounds: tuple[float, float]) -> tuple[float, bool]:
    """Where Σ r² reaches ``crit`` on one side of the optimum (the profile likelihood's bound).

    Starts at the Gauss–Newton prediction ``θ̂ ± √((crit − SSR_min)/Σ J²)``, steps outwards
    while inside, then regula falsi on the fine model until Σ r² is within 5 % of
    ``crit − SSR_min`` of ``crit``.  Returns the bound in θ and whether the profile closed
    inside the range (False: still below ``crit`` at the range end).
    """
    end = bounds[1] if side > 0 else bounds[0]
    delta = crit - ssr_min
    if not delta > 0:
        return theta_hat, True                          # a perfect fit: no spread to show
    guess = theta_hat + side * math.sqrt(delta / info) if info > 0 else end
    inner, f_in = theta_hat, -delta
    outer, f_out = None, math.nan
    trial = guess if side * (end - guess) > 0 else end
    for _ in range(8):
        f = _ssr(group.residuals(math.exp(trial))) - crit
        if abs(f) <= 0.05 * delta and math.isfinite(f):
            return trial, True
        if f <= 0:
            if trial == end:
                return end, False
            inner, f_in = trial, f
        else:
            outer, f_out = trial, (f if math.isfinite(f) else 10 * delta)
        if outer is None:
            trial = theta_hat + 2.0 * (inner - theta_hat)
            trial = trial if side * (end - trial) > 0 else end
        else:
            trial = inner + (outer - inner) * (-f_in) / (f_out - f_in)
            if abs(outer - inner) < 1e-5:
                return trial, True
    if outer is None:
        return inner, True
    return inner + (outer - inner) * (-f_in) / (f_out - f_in), True


def _zeta_effect(points: Sequence[TestPoint], rotor: Rotor, mu: float, zeta: float,
                 overrides: Overrides, step: float = 0.02) -> None:
    """Set d ln A / d ln ζ of each point at μ, to carry ζ's uncertainty into μ's interval.

    The model with ζ (1 + step) on the point's fine mesh, warm-started from its solution at μ
    (the coarse mesh misjudges it by up to 3x where the flap sticks and slips).
    """
    cache = ModelCache()
    shifted = Overrides(mu=overrides.mu, zeta=zeta * (1 + step))
    for p in points:
        cond, _ = operating_point(rotor, **p.kw)
        model = cache.model(rotor, shifted, cond).with_friction(mu)
        ne = p.response.fine_elements
        warm = p.response._last.get(ne)
        sol = _solve(model, ne, model.rotor.analysis.time_element_order, warm)
        amp1 = _amplitude(model, sol)
        amp0 = p.model_amplitude
        p.sensitivity_zeta = math.log(amp1 / amp0) / math.log1p(step) \
            if amp0 > 0 and amp1 > 0 else math.nan


@single_threaded
def fit_mu(rotor: Rotor, points: Sequence[TestPoint], bearing: bool,
           zeta: tuple | None = None, mu_range: tuple[float, float] = MU_RANGE,
           threshold: float = SENSITIVITY_THRESHOLD, cache: ModelCache | None = None) -> MuFit:
    """Fit μ of one bearing group to its test points (see the module notes).

    Parameters
    ----------
    rotor : Rotor
        The configuration (its μ for the group is the starting value).
    points : sequence of TestPoint
        The group's points (excluded ones are carried through to the report).
    bearing : bool
        The group: thrust bearing fitted or not.
    zeta : (float, float[, str]), optional
        Identified actuator damping ratio, its standard uncertainty (and its method): the model
        uses it and the μ interval carries its uncertainty (d ln A / d ln ζ of each point);
        None keeps the configuration's ζ.
    mu_range : (float, float)
        Search range of μ [-].
    threshold : float
        Points with ``|d ln A / d ln μ|`` below it are left out.
    cache : ModelCache, optional
        Assembled models (shared with other groups).

    Returns
    -------
    MuFit
    """
    name = "mu_bearing" if bearing else "mu_no_bearing"
    fit = MuFit(parameter=name, points=list(points))
    cache = ModelCache(max_models=64) if cache is None else cache
    overrides = Overrides(zeta=zeta[0]) if zeta is not None else Overrides()
    candidates = [p for p in points if not p.exclusion]
    excluded = [f"{p.run_id}: {p.exclusion}" for p in points if p.exclusion]
    for p in candidates:
        try:
            cond, _ = operating_point(rotor, **p.kw)
            model = cache.model(rotor, overrides, cond)
        except SmartrotorError as exc:
            p.exclusion = f"model: {exc}"
            excluded.append(f"{p.run_id}: {p.exclusion}")
            continue
        # the FET operators of every drive frequency and both meshes stay in the workspace
        model.workspace.fet.max_entries = max(model.workspace.fet.max_entries, 24)
        p.response = FlapResponse(model)
    candidates = [p for p in candidates if p.response is not None]
    lo, hi = (math.log(v) for v in mu_range)
    mu0 = rotor.friction.mu_bearing if bearing else rotor.friction.mu_no_bearing
    mu0 = min(max(mu0, mu_range[0]), mu_range[1])
    if not candidates:
        # usable points at 0 rpm only: measured, but the hinge carries no load there, so the
        # amplitude does not depend on mu at all (d ln A/d ln mu = 0): not identifiable
        at_rest = [p for p in points if p.exclusion.startswith("0 rpm")]
        for p in at_rest:
            p.sensitivity = 0.0
        if at_rest:
            fit.status = "not_identifiable"
            fit.reason = (f"all {len(at_rest)} usable point(s) insensitive to mu: at 0 rpm the "
                          "hinge carries no load (d ln A/d ln mu = 0)")
            fit.details = (f"threshold {threshold:g}; left out: {'; '.join(excluded)}")
        else:
            fit.status, fit.reason = "no_data", _no_data_reason(points)
        return fit

    # 1. coarse mesh: Gauss-Newton from the configured value; if that finds no point that
    # carries mu (e.g. a start where the flap sticks) or ends at a bound, the best of a
    # factor-4 grid is where the fine search starts
    group = _Group(candidates)

    def coarse_fit(start: float) -> tuple[float, np.ndarray, np.ndarray]:
        theta_, r_, j_, _ = _gauss_newton(group, math.log(start), True, 0.01, 6, (lo, hi),
                                          secant_only=True)
        return theta_, r_, j_

    theta_c, r_c, j_c = coarse_fit(mu0)
    s_c = j_c / (1.0 + r_c)
    if not np.any(np.abs(s_c) >= threshold) or theta_c in (lo, hi):
        grid = sorted({mu0 * 4.0**k for k in range(-4, 3) if mu_range[0] <= mu0 * 4.0**k
                       <= mu_range[1]} | set(mu_range))
        scan = [_ssr(group.residuals(mu, coarse=True)) for mu in grid]
        best = grid[int(np.argmin(scan))]
        if best != mu0:                     # the fine search starts from the best grid point
            theta_c = math.log(best)
            r_c, j_c = group.residuals_and_jacobian(best, coarse=True)
            s_c = j_c / (1.0 + r_c)
    mu_c = math.exp(theta_c)
    coarse_s = dict(zip((id(p) for p in candidates), s_c, strict=True))

    # 2. fine mesh (the prediction's) at the coarse optimum: sensitivities, exclusions; 3. Gauss-
    # Newton on the fine mesh.  If the optimum moves far from where the points were classified,
    # they are classified again there (sensitivity depends on mu: a stuck flap has none).  A
    # point far below the threshold on the coarse mesh (a quarter of it: the coarse slope can be
    # off by a factor of three where the flap sticks) is not solved on the fine mesh.
    mu_ref = mu_c
    for _attempt in range(3):
        for p in candidates:
            if p.exclusion.startswith("insensitive"):
                p.exclusion = ""
            if abs(coarse_s.get(id(p), math.inf)) < 0.25 * threshold:
                p.sensitivity = coarse_s[id(p)]
                p.model_amplitude = p.response.amplitude(mu_ref, coarse=True)
                p.exclusion = (f"insensitive: |d ln A/d ln mu| = {abs(p.sensitivity):.2g} < "
                               f"{threshold:g} (coarse mesh, at mu = {mu_ref:.3g})")
                continue
            amp, slope = p.response.choose_mesh(mu_ref)
            p.sensitivity = mu_ref * slope / amp if amp > 0 else math.nan
            p.model_amplitude = amp
            if not math.isfinite(amp):
                p.exclusion = "model solution did not converge"
            elif not abs(p.sensitivity) >= threshold:
                p.exclusion = (f"insensitive: |d ln A/d ln mu| = {abs(p.sensitivity):.2g} < "
                               f"{threshold:g} (at mu = {mu_ref:.3g})")
        used = [p for p in candidates if not p.exclusion]
        if not used:
            break
        group = _Group(used)
        first = (_residuals(used, [p.model_amplitude for p in used]),
                 np.array([p.sensitivity * p.model_amplitude / p.measured for p in used]))
        theta, r, jac, _ = _gauss_newton(group, math.log(mu_ref), False, 2e-5, 10, (lo, hi),
                                         first)
        if abs(theta - math.log(mu_ref)) < 0.1:
            break
        mu_ref = math.exp(theta)
        # far from the coarse optimum: the coarse filter again, at the new reference
        r_all, j_all = _Group(candidates).residuals_and_jacobian(mu_ref, coarse=True)
        coarse_s = dict(zip((id(p) for p in candidates), j_all / (1.0 + r_all), strict=True))
    insensitive = [p for p in candidates if p.exclusion.startswith("insensitive")]
    excluded += [f"{p.run_id}: {p.exclusion}" for p in candidates if p.exclusion]
    fit.n = len(used)
    note_excl = (f"; left out: {'; '.join(excluded)}" if excluded else "")
    if not used:
        fit.status = "not_identifiable" if insensitive else "no_data"
        fit.reason = (f"all {len(insensitive)} usable point(s) insensitive to mu (|d ln A/d ln "
                      f"mu| < {threshold:g})" if insensitive else _no_data_reason(points))
        if insensitive and any(math.isclose(mu_ref, b, rel_tol=1e-9) for b in mu_range):
            fit.status, fit.value = "at_bound", mu_ref
            fit.reason = (f"the best fit is at the end of the search range [{mu_range[0]:g}, "
                          f"{mu_range[1]:g}], where no point is sensitive to mu: mu is not "
                          "determined by these data")
        fit.details = f"threshold {threshold:g}{note_excl}"
        fit.evaluations = sum(p.response.solves for p in candidates)
        return fit
    mu = math.exp(theta)
    for p, ri, ji in zip(used, r, jac, strict=True):
        p.model_amplitude = (1.0 + ri) * p.measured
        p.sensitivity = ji / (1.0 + ri)
    ssr_min = _ssr(r)
    info = float(jac @ jac)
    n = len(used)
    fit.value = mu
    rms = math.sqrt(ssr_min / n)
    fit.details = (f"{n} point(s), rms residual {100 * rms:.2g} %, threshold {threshold:g}, "
                   f"zeta {zeta[0] if zeta else rotor.damping.actuator_modal_damping:.4g} "
                   f"({_zeta_source(zeta)})"
                   f"{note_excl}")
    at_bound = theta <= lo + 1e-9 or theta >= hi - 1e-9
    if at_bound:
        fit.status = "at_bound"
        fit.reason = (f"the best fit is at the end of the search range "
                      f"[{mu_range[0]:g}, {mu_range[1]:g}]: mu is not determined by these data")
        fit.evaluations = sum(p.response.solves for p in candidates)
        return fit
    if n < 2:
        fit.status = "no_interval"
        fit.reason = ("one sensitive point: mu matches it exactly, and no residual is left to "
                      "estimate the noise")
        fit.evaluations = sum(p.response.solves for p in candidates)
        return fit

    # 4. profile likelihood: {mu : SSR(mu) <= SSR_min (1 + F(1, n-1) / (n - 1))}
    f_crit = special.fdtri(1, n - 1, CONFIDENCE)
    crit = ssr_min * (1.0 + f_crit / (n - 1))
    t_lo, closed_lo = _profile_bound(group, theta, ssr_min, crit, info, -1, (lo, hi))
    t_hi, closed_hi = _profile_bound(group, theta, ssr_min, crit, info, +1, (lo, hi))
    # 5. the uncertainty of the identified zeta the model uses, carried into mu's interval
    widen = 0.0
    if zeta is not None and zeta[1] > 0 and info > 0:
        _zeta_effect(used, rotor, mu, zeta[0], overrides)
        jz = np.array([p.sensitivity_zeta * (1 + ri) for p, ri in zip(used, r, strict=True)])
        if np.all(np.isfinite(jz)):
            dtheta_dlnzeta = -float(jac @ jz) / info
            widen = special.ndtri(0.5 + CONFIDENCE / 2) * abs(dtheta_dlnzeta) * zeta[1] / zeta[0]
            fit.details += (f"; zeta's uncertainty adds +-{100 * widen:.2g} % "
                            f"(d ln mu/d ln zeta = {dtheta_dlnzeta:.3g})")
    fit.ci_low = math.exp(theta - math.hypot(theta - t_lo, widen)) if closed_lo else 0.0
    fit.ci_high = math.exp(theta + math.hypot(t_hi - theta, widen)) if closed_hi \
        else mu_range[1]
    fit.identifiable = closed_lo and closed_hi
    if not fit.identifiable:
        fit.status = "not_identifiable"
        open_sides = [s for s, c in (("lower", closed_lo), ("upper", closed_hi)) if not c]
        fit.reason = (f"the profile likelihood does not close at the {' and '.join(open_sides)} "
                      f"end of the search range [{mu_range[0]:g}, {mu_range[1]:g}]")
    fit.evaluations = sum(p.response.solves for p in candidates)
    return fit


def _zeta_source(zeta: tuple | None) -> str:
    if zeta is None:
        return "configured"
    return str(zeta[2]) if len(zeta) > 2 else "identified"


def _no_data_reason(points: Sequence[TestPoint]) -> str:
    if not points:
        return "no response test points"
    reasons = sorted({p.exclusion.split(":")[0] for p in points if p.exclusion})
    return f"no usable point among {len(points)} ({', '.join(reasons)})"


def group_points(rotor: Rotor, rows: Sequence[Mapping[str, Any]],
                 facility: str) -> dict[bool, list[TestPoint]]:
    """Return the test points by bearing group (True: thrust bearing fitted)."""
    groups: dict[bool, list[TestPoint]] = {}
    for p in select_points(rotor, rows, facility):
        groups.setdefault(p.bearing, []).append(p)
    return groups


def identify_mu(rotor: Rotor, rows: Sequence[Mapping[str, Any]], facility: str,
                campaign: str = "", zeta: tuple | None = None,
                mu_range: tuple[float, float] = MU_RANGE,
                threshold: float = SENSITIVITY_THRESHOLD) -> list[dict[str, Any]]:
    """μ (with and without the thrust bearing) from response rows (``test_points.csv``).

    Returns
    -------
    list of dict
        Rows of ``identified.csv``, one per bearing group present in ``rows`` (also when
        nothing could be fitted: the status says why).
    """
    return [f.row(campaign) for f in fit_groups(rotor, rows, facility, zeta, mu_range,
                                                 threshold)]


def fit_groups(rotor: Rotor, rows: Sequence[Mapping[str, Any]], facility: str,
                zeta: tuple | None, mu_range: tuple[float, float],
                threshold: float) -> list[MuFit]:
    """Fit μ in each group of points (with and without the thrust bearing)."""
    cache = ModelCache(max_models=64)
    return [fit_mu(rotor, pts, bearing, zeta, mu_range, threshold, cache)
            for bearing, pts in sorted(group_points(rotor, rows, facility).items())]
