"""Identification of the actuator damping ratio ζ and the hinge friction coefficient μ.

One campaign at a time (:func:`identify_campaign`, writing ``identified.csv`` and
``identification_points.csv`` in the campaign's processed folder), gathered into
``identified_parameters.csv`` by :func:`gather_identified`.  The identification reads the
campaign's measurements only (``test_points.csv``, ``ringdowns.csv``, the calibrated ring-down
records) and never the predictions, which use its result: the workflow stays acyclic.

- **ζ, bench ring-downs** (0 rpm, ``ringdowns.csv``): the moving-block ζ of every record that
  passed, corrected by the estimator's own bias found by a parametric bootstrap at the record's
  ζ, frequency, noise and length (:func:`smartrotor.signal.damping.zeta_bootstrap`); the 95 %
  interval combines the spread over the repeats with the bootstrap's spread of one estimate
  (the larger of the two, since three repeats say little about a variance).
- **μ, forced responses** (``test_points.csv``, rpm > 0): the coefficient that makes the coupled
  model's first-harmonic flap amplitude match the measured ones (relative residuals), fitted by
  Gauss–Newton in ln μ with the slope ∂A/∂μ of every point (:func:`amplitude_and_slope`):
  a coarse time mesh first, then the mesh the prediction itself uses.  The 95 % interval is the
  profile likelihood's (F test on the residual sum of squares, the noise estimated from the
  residuals); where the profile does not close within :data:`MU_RANGE` the parameter is
  reported as not identifiable.  Points where ``|d ln A / d ln μ|`` is below
  :data:`SENSITIVITY_THRESHOLD` carry no information on μ and are left out (and listed).
- **ζ and μ, loaded ring-downs** (rpm > 0): viscous and Coulomb decay separated on one record by
  :func:`smartrotor.signal.damping.coulomb_waveform_fit`; the dead band ``Δ = F_c/k`` gives the
  friction moment ``|h_f| = Δ I ω_n²`` with the flap mode's inertia ``I = 1/r_δ²`` from the
  model, and μ follows from the hinge normal force of eq. 27.

Points with and without the thrust bearing identify ``mu_bearing`` and ``mu_no_bearing``
separately.  Every outcome is a row: a group with no usable point, only insensitive points, a
fit at the end of the range or a ring-down with too few cycles is reported with its status and
reason, never dropped.
"""

from __future__ import annotations

import datetime as _dt
import math
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import special

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import ConfigError, InputError, SmartrotorError
from smartrotor.fileio import atomic_write_text, csv_number, read_csv, write_csv
from smartrotor.physics._blas import single_threaded
from smartrotor.physics.condition import Overrides, operating_point
from smartrotor.physics.coupled import CoupledModel, flap_mode
from smartrotor.physics.hinge import flap_friction_magnitude
from smartrotor.physics.model import ModelCache
from smartrotor.physics.solve.fet import (
    PeriodicSolution,
    magnitude_sensitivity,
    solve_fet,
    solve_periodic,
)
from smartrotor.pipeline.campaigns import rotor_file, rotor_problems
from smartrotor.pipeline.points import ENVIRONMENT, conditions
from smartrotor.records.campaign import load_campaign
from smartrotor.units import rpm_to_rad_s, yes_no
from smartrotor.yamlload import safe_loader

#: Columns of ``identified.csv`` and ``identified_parameters.csv``.
COLUMNS = ["campaign", "parameter", "value", "ci_low", "ci_high", "method", "n", "status",
           "identifiable", "reason", "details"]
#: Columns of ``identification_points.csv`` (one row per test point and ring-down).
POINT_COLUMNS = [
    "campaign", "run_id", "kind", "series", "parameter", "rpm", "excitation_hz", "bearing",
    "used", "exclusion", "measured_amplitude_deg", "model_amplitude_deg", "residual_pct",
    "dlnA_dlnmu", "dlnA_dlnzeta", "time_elements",
    "zeta_decay", "zeta_decay_std", "zeta_model", "frequency_hz", "friction_amplitude_deg",
    "friction_amplitude_std_deg", "friction_moment_Nm", "mu", "mu_std", "half_cycles",
]
IDENTIFIED_FILE = "identified.csv"
POINTS_FILE = "identification_points.csv"

#: points with |d ln A / d ln μ| below this carry no information on μ: a 0.1 % amplitude error
#: would move μ by more than 5 %; they are left out of the fit and listed
SENSITIVITY_THRESHOLD = 0.02
#: search range of μ [-]; a profile that does not close inside it means "not identifiable"
MU_RANGE = (1e-3, 1.0)
#: time elements of the coarse mesh the μ search starts on (the fine mesh is the prediction's)
COARSE_ELEMENTS = 16
#: relative step of the finite-difference slope ∂A/∂μ (until the FET sensitivity replaces it)
SLOPE_STEP = 5e-3
#: parametric-bootstrap replicas per ring-down for the bias and spread of the moving block
BOOTSTRAP_REPLICAS = 100
CONFIDENCE = 0.95
METHODS = {
    "forced_response": "forced_response_profile",
    "bench_ringdown": "bench_ringdown_moving_block",
    "loaded_ringdown": "loaded_ringdown_coulomb",
}


# --------------------------------------------------------------------------------------------
# The model interface of the μ fit
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# Test points
# --------------------------------------------------------------------------------------------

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


def _flag(row: Mapping[str, Any], key: str) -> bool | None:
    value = row.get(key)
    if value is None or (isinstance(value, str) and not value.strip()):
        return None
    return yes_no(value)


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
        bearing = _flag(row, "bearing")
        point = TestPoint(row=row, run_id=run_id, kw={}, measured=math.nan,
                          bearing=default_bearing if bearing is None else bearing)
        status = (row.get("status") or "ok").strip()
        usable = _flag(row, "usable_for_identification")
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


# --------------------------------------------------------------------------------------------
# μ from forced responses
# --------------------------------------------------------------------------------------------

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
    return [f.row(campaign) for f in _fit_groups(rotor, rows, facility, zeta, mu_range,
                                                 threshold)]


def _fit_groups(rotor: Rotor, rows: Sequence[Mapping[str, Any]], facility: str,
                zeta: tuple | None, mu_range: tuple[float, float],
                threshold: float) -> list[MuFit]:
    cache = ModelCache(max_models=64)
    return [fit_mu(rotor, pts, bearing, zeta, mu_range, threshold, cache)
            for bearing, pts in sorted(group_points(rotor, rows, facility).items())]


# --------------------------------------------------------------------------------------------
# ζ from bench ring-downs
# --------------------------------------------------------------------------------------------

def _record_channels(records_dir: Path | None, run_id: str
                     ) -> tuple[np.ndarray, np.ndarray | None, float] | None:
    """Calibrated flap [rad], drive [V] and sample rate of a ring-down's HDF5 record."""
    from smartrotor.records.store import read_record_h5

    if records_dir is None:
        return None
    path = Path(records_dir) / f"{run_id}.h5"
    if not path.is_file():
        return None
    channels, attrs = read_record_h5(path)
    if "flap" not in channels or not attrs.get("sample_rate_hz"):
        return None
    drive = channels.get("drive", channels.get("drive_s1"))
    return (np.asarray(channels["flap"][0], dtype=float),
            None if drive is None else np.asarray(drive[0], dtype=float),
            float(attrs["sample_rate_hz"]))


def _ringdown_rpm(row: Mapping[str, Any]) -> float:
    rpm = csv_number(row, "rpm")
    return 0.0 if rpm is None else rpm


def _ringdown_exclusion(row: Mapping[str, Any]) -> str:
    status = (row.get("status") or "ok").strip()
    if status != "ok":
        return f"record {status}: {row.get('error') or 'no detail'}"
    if _flag(row, "usable_for_identification") is False:
        return ("flagged unusable for identification: "
                f"{row.get('exclusion_reason') or 'no reason given'}")
    return ""


def _point_row(campaign: str, row: Mapping[str, Any], kind: str, **values: Any) -> dict:
    out = {"campaign": campaign, "run_id": row.get("run_id"), "kind": kind,
           "series": row.get("series"), "rpm": csv_number(row, "measured_rpm")
           or csv_number(row, "rpm"), "excitation_hz": csv_number(row, "excitation_hz")}
    out.update(values)
    return out


def identify_zeta(rows: Sequence[Mapping[str, Any]], campaign: str = "",
                  records_dir: str | Path | None = None,
                  n_bootstrap: int = BOOTSTRAP_REPLICAS) -> tuple[dict[str, Any], list[dict]]:
    """ζ of the bender–flap mode from the bench ring-downs (0 rpm rows of ``ringdowns.csv``).

    Each record's moving-block ζ is corrected by the estimator's bias from a parametric
    bootstrap of its calibrated record (``records_dir/<run_id>.h5``; without it the row's own
    bootstrap spread is used and no correction is made, which ``details`` says).  With n
    records, the standard uncertainty of the mean is ``σ_b/√n`` (σ_b: the bootstrap spread of
    one estimate, rms over the records, known from ``n_bootstrap`` replicas: normal quantile),
    unless the spread s of the corrected estimates over the repeats is significantly larger
    (``s²/σ_b² > χ²₀.₉₅(n − 1)/(n − 1)``: the records differ by more than their noise), when
    it is ``s/√n`` with Student's t (n − 1 degrees of freedom).

    Returns
    -------
    row : dict
        The ``zeta`` row of ``identified.csv`` (status ``no_data`` when no bench ring-down
        passed).
    points : list of dict
        One row of ``identification_points.csv`` per bench ring-down.
    """
    records = Path(records_dir) if records_dir is not None else None
    points, used = [], []
    for i, row in enumerate(rows):
        if _ringdown_rpm(row) > 0:
            continue
        reason = _ringdown_exclusion(row)
        z = csv_number(row, "zeta_moving_block")
        if not reason and z is None:
            reason = "no moving-block estimate"
        bias, std, how = 0.0, csv_number(row, "zeta_std_bootstrap"), "row"
        if not reason:
            rec = _record_channels(records, str(row.get("run_id")))
            if rec is not None:
                try:
                    b = _bootstrap(rec, n_bootstrap, i)
                    z, bias, std, how = b.zeta, b.bias, b.std, "record"
                except InputError as exc:
                    reason = f"bootstrap: {exc}"
        points.append(_point_row(
            campaign, row, "bench_ringdown", parameter="zeta", used=not reason,
            exclusion=reason, zeta_decay=z, zeta_decay_std=std,
            zeta_model=None if reason or z is None else z - bias,
            frequency_hz=csv_number(row, "frequency_hz")))
        if not reason:
            used.append((z - bias, std if std is not None else math.nan, bias, how))
    out = {"campaign": campaign, "parameter": "zeta", "method": METHODS["bench_ringdown"],
           "n": len(used), "value": math.nan, "ci_low": math.nan, "ci_high": math.nan,
           "identifiable": False, "status": "ok", "reason": "", "details": ""}
    if not used:
        out["status"] = "no_data"
        out["reason"] = ("no bench ring-down (0 rpm) that passed" if points or not rows
                         else "no bench ring-down (0 rpm) in ringdowns.csv")
        return out, points
    zc = np.array([u[0] for u in used])
    sb = np.array([u[1] for u in used])
    n = zc.size
    value = float(zc.mean())
    s_rep = float(zc.std(ddof=1)) if n > 1 else math.nan
    s_boot = float(np.sqrt(np.nanmean(sb**2))) if np.any(np.isfinite(sb)) else math.nan
    out["value"] = value
    if not (math.isfinite(s_rep) or math.isfinite(s_boot)):
        out["status"] = "no_interval"
        out["reason"] = "one ring-down without a bootstrap: no estimate of its uncertainty"
        return out, points
    # the repeats' scatter counts when it is significantly larger than the estimator's own
    # (variation between records beyond the noise: F test at 5 %), else the bootstrap's
    use_t = math.isfinite(s_rep) and (not math.isfinite(s_boot) or (
        s_rep**2 / s_boot**2 > 2 * special.gammaincinv((n - 1) / 2, CONFIDENCE) / (n - 1)))
    spread = s_rep if use_t else s_boot
    u = spread / math.sqrt(n)
    if math.isfinite(s_boot):
        u = math.hypot(u, s_boot / math.sqrt(n_bootstrap * n))   # the bias correction's own
    k = special.stdtrit(n - 1, 0.5 + CONFIDENCE / 2) if use_t else \
        special.ndtri(0.5 + CONFIDENCE / 2)
    out.update(ci_low=value - k * u, ci_high=value + k * u, identifiable=True)
    if not out["ci_low"] > 0.0:
        # a damping ratio is positive: an interval reaching zero means the ring-downs do not fix
        # it (ring-downs that do not decay are refused by the ingest)
        out.update(identifiable=False, status="not_identifiable",
                   reason=(f"the 95 % interval [{out['ci_low']:.3g}, {out['ci_high']:.3g}] "
                           "reaches zeta <= 0: the ring-downs "
                           f"({', '.join(f'{z:.3g}' for z in zc)}) do not fix a positive "
                           "damping ratio"))
    biases = [u_[2] for u_ in used]
    corrected = all(u_[3] == "record" for u_ in used)
    out["details"] = (
        f"moving block on {n} ring-down(s), each corrected by its parametric-bootstrap bias "
        f"({n_bootstrap} replicas; mean bias {np.mean(biases):+.2g}); spread over repeats "
        f"{s_rep:.2g}, bootstrap spread of one estimate {s_boot:.2g}; "
        f"{'Student t' if use_t else 'normal'} 95 %" if corrected else
        f"moving block on {n} ring-down(s) (no calibrated record: no bias correction, the "
        f"rows' bootstrap spread {s_boot:.2g}); spread over repeats {s_rep:.2g}")
    cross = [csv_number(r, "zeta_cross_check") for r in rows if _ringdown_rpm(r) == 0
             and not _ringdown_exclusion(r)]
    cross = [c for c in cross if c is not None]
    if cross:
        out["details"] += f"; matrix-pencil cross-check mean {np.mean(cross):.4g}"
    return out, points


def _bootstrap(rec: tuple[np.ndarray, np.ndarray | None, float], n: int, seed: int):
    from smartrotor.signal.damping import zeta_bootstrap

    flap, drive, fs = rec
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return zeta_bootstrap(flap, fs, drive, n=n, seed=seed)


# --------------------------------------------------------------------------------------------
# ζ and μ from loaded ring-downs
# --------------------------------------------------------------------------------------------

@dataclass
class LoadedRingdown:
    """One loaded ring-down analysed (a row of ``identification_points.csv``)."""

    row: Mapping[str, Any]
    bearing: bool
    exclusion: str = ""
    zeta_decay: float = math.nan
    zeta_decay_std: float = math.nan
    zeta_model: float = math.nan
    zeta_model_std: float = math.nan
    frequency_hz: float = math.nan
    delta: float = math.nan
    delta_std: float = math.nan
    moment: float = math.nan
    mu: float = math.nan
    mu_std: float = math.nan
    half_cycles: int = 0
    note: str = ""


def analyse_loaded_ringdown(rotor: Rotor, row: Mapping[str, Any], facility: str,
                            record: tuple[np.ndarray, np.ndarray | None, float],
                            coupling: str = "none") -> LoadedRingdown:
    """ζ and μ from one ring-down with the hinge loaded (rpm > 0).

    The viscous + Coulomb single-mode decay is fitted to the record's waveform
    (:func:`smartrotor.signal.damping.coulomb_waveform_fit`): ζ of the decay and the dead band
    ``Δ = F_c/k`` [rad].  The friction moment is ``|h_f| = Δ I ω_n²`` with ω_n from the fit and
    the inertia of the flap mode ``I = 1/r_δ²`` (r_δ: flap rotation of the mass-normalised first
    actuator mode of the model at this rotor speed), and ``μ = |h_f| / |h_f|(μ = 1)`` from
    eq. 27 at the run sheet's rotor speed and bearing.  The decay's ζ includes what the air
    adds to the mode (in hover); the model's modal ζ is the one whose flap-mode eigenvalue has
    that damping ratio (two eigen-analyses, linear in between).

    Parameters
    ----------
    rotor : Rotor
    row : mapping
        The row of ``ringdowns.csv``.
    facility : {"hover_stand", "vacuum_chamber"}
    record : (flap [rad], drive [V] or None, sample rate [Hz])
    coupling : str
        Blade coupling of the ring-down's model (``"none"``: the actuator mode alone, as the
        virtual rig's ring-downs).
    """
    from smartrotor.signal.damping import ringdown

    bearing = _flag(row, "bearing")
    bearing = rotor.friction.bearing_installed if bearing is None else bearing
    out = LoadedRingdown(row=row, bearing=bearing)
    flap, drive, fs = record
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = ringdown(np.degrees(flap), fs, drive=drive, n_bootstrap=0)
        except InputError as exc:
            out.exclusion = f"too few cycles: no usable free decay ({exc})"
            return out
    fit = res.coulomb
    if fit is None or fit.method != "waveform":
        detail = "; ".join(w for w in res.warnings if "coulomb" in w) or "no fit"
        out.exclusion = f"too few cycles for the viscous + Coulomb fit ({detail})"
        return out
    out.half_cycles = fit.n_peaks
    if fit.n_peaks < 3:
        out.exclusion = (f"too few cycles: the flap sticks after {fit.n_peaks} half cycle(s); "
                         "three are needed to separate viscous from Coulomb damping")
        return out
    zeta, delta = fit.zeta, math.radians(fit.friction_amplitude)
    out.zeta_decay, out.zeta_decay_std = zeta, fit.zeta_std
    out.delta, out.delta_std = delta, math.radians(fit.friction_amplitude_std)
    out.frequency_hz = fit.frequency_hz
    if fit.rms_residual > 3.0 * math.degrees(res.window.noise) * 1.0:
        out.note = (f"the single-mode decay leaves {fit.rms_residual:.2g} deg rms "
                    f"({fit.rms_residual / math.degrees(res.window.noise):.1f}x the noise)")
    rpm = _ringdown_rpm(row)
    omega = rpm_to_rad_s(rpm)
    try:
        cond, _ = operating_point(rotor, rpm=rpm, excitation_hz=fit.frequency_hz,
                                  voltage_rms=0.0, environment=ENVIRONMENT[facility],
                                  bearing=bearing, coupling=coupling)
        model = _assemble(rotor, cond)
        per_unit = flap_friction_magnitude(rotor, omega, bearing, mu=1.0)
    except SmartrotorError as exc:
        out.exclusion = f"model: {exc}"
        return out
    inertia = 1.0 / float(model.delta_row[0]) ** 2
    omega_n = 2 * math.pi * fit.frequency_hz / math.sqrt(1.0 - zeta * zeta)
    out.moment = delta * inertia * omega_n**2
    out.mu = out.moment / per_unit
    rel = fit.friction_amplitude_std / fit.friction_amplitude if fit.friction_amplitude > 0 \
        else math.inf
    out.mu_std = out.mu * rel if math.isfinite(rel) else math.inf
    if not fit.friction_amplitude > 0:
        out.exclusion = "no Coulomb decrement found (the fit's dead band is zero)"
    # modal ζ of the model whose flap mode decays as measured
    z0 = rotor.damping.actuator_modal_damping
    try:
        lam0 = flap_mode(model)[0]
        model1 = _assemble(Overrides(zeta=min(z0 * 1.1 + 1e-3, 0.99)).apply(rotor), cond)
        lam1 = flap_mode(model1)[0]
        zm0, zm1 = -lam0.real / abs(lam0), -lam1.real / abs(lam1)
        slope = (zm1 - zm0) / (min(z0 * 1.1 + 1e-3, 0.99) - z0)
        out.zeta_model = z0 + (zeta - zm0) / slope
        out.zeta_model_std = fit.zeta_std / abs(slope)
    except (SmartrotorError, np.linalg.LinAlgError, ZeroDivisionError) as exc:
        out.note = (out.note + "; " if out.note else "") + f"modal zeta not mapped: {exc}"
    return out


def _assemble(rotor: Rotor, condition) -> CoupledModel:
    from smartrotor.physics.coupled import assemble

    return assemble(rotor, condition)


def _combine(values: Sequence[float], stds: Sequence[float]) -> tuple[float, float, str]:
    """Inverse-variance mean of independent estimates and its standard uncertainty.

    The uncertainty is scaled by the Birge ratio √(χ²/(n − 1)) when the estimates scatter more
    than their own uncertainties allow.
    """
    v, s = np.asarray(values, dtype=float), np.asarray(stds, dtype=float)
    if v.size == 1 or not np.all(np.isfinite(s) & (s > 0)):
        return float(v.mean()), float(s[0]) if v.size == 1 else float(v.std(ddof=1)), \
            "one record" if v.size == 1 else "mean of the records, their spread"
    w = 1.0 / s**2
    mean = float(np.sum(w * v) / np.sum(w))
    u = float(1.0 / math.sqrt(np.sum(w)))
    chi2 = float(np.sum(w * (v - mean) ** 2))
    birge = math.sqrt(chi2 / (v.size - 1))
    how = f"inverse-variance mean of {v.size} records"
    if birge > 1:
        u *= birge
        how += f", scaled by the records' scatter (Birge ratio {birge:.2g})"
    return mean, u, how


def identify_loaded_ringdowns(rotor: Rotor, rows: Sequence[Mapping[str, Any]], facility: str,
                              campaign: str = "", records_dir: str | Path | None = None,
                              coupling: str = "none") -> tuple[list[dict], list[dict]]:
    """μ (per bearing group) and ζ from the campaign's loaded ring-downs (rpm > 0).

    Returns
    -------
    rows : list of dict
        Rows of ``identified.csv`` (method ``loaded_ringdown_coulomb``): one ``zeta`` row and
        one μ row per bearing group present, each with its status.
    points : list of dict
        One row of ``identification_points.csv`` per loaded ring-down.
    """
    records = Path(records_dir) if records_dir is not None else None
    analysed: list[LoadedRingdown] = []
    for row in rows:
        if _ringdown_rpm(row) <= 0:
            continue
        bearing = _flag(row, "bearing")
        bearing = rotor.friction.bearing_installed if bearing is None else bearing
        reason = _ringdown_exclusion(row)
        if reason:
            analysed.append(LoadedRingdown(row=row, bearing=bearing, exclusion=reason))
            continue
        rec = _record_channels(records, str(row.get("run_id")))
        if rec is None:
            analysed.append(LoadedRingdown(row=row, bearing=bearing, exclusion=(
                f"calibrated record {row.get('run_id')}.h5 not found in {records}")))
            continue
        analysed.append(analyse_loaded_ringdown(rotor, row, facility, rec, coupling))
    points = []
    for a in analysed:
        points.append(_point_row(
            campaign, a.row, "loaded_ringdown",
            parameter="mu_bearing" if a.bearing else "mu_no_bearing", bearing=a.bearing,
            used=not a.exclusion, exclusion=a.exclusion or a.note, zeta_decay=a.zeta_decay,
            zeta_decay_std=a.zeta_decay_std, zeta_model=a.zeta_model,
            frequency_hz=a.frequency_hz, friction_amplitude_deg=math.degrees(a.delta),
            friction_amplitude_std_deg=math.degrees(a.delta_std), friction_moment_Nm=a.moment,
            mu=a.mu, mu_std=a.mu_std, half_cycles=a.half_cycles))
    if not analysed:
        return [], points
    out = []
    method = METHODS["loaded_ringdown"]
    z95 = special.ndtri(0.5 + CONFIDENCE / 2)
    for bearing in sorted({a.bearing for a in analysed}):
        group = [a for a in analysed if a.bearing == bearing]
        ok = [a for a in group if not a.exclusion and math.isfinite(a.mu)]
        name = "mu_bearing" if bearing else "mu_no_bearing"
        row = {"campaign": campaign, "parameter": name, "method": method, "n": len(ok),
               "value": math.nan, "ci_low": math.nan, "ci_high": math.nan,
               "identifiable": False, "status": "ok", "reason": "", "details": ""}
        if not ok:
            row["status"] = "no_data"
            row["reason"] = "no usable loaded ring-down: " + "; ".join(
                f"{a.row.get('run_id')}: {a.exclusion}" for a in group)
        else:
            mu, u, how = _combine([a.mu for a in ok], [a.mu_std for a in ok])
            row.update(value=mu, ci_low=max(mu - z95 * u, 0.0), ci_high=mu + z95 * u,
                       identifiable=math.isfinite(u))
            row["details"] = (f"dead band of the viscous + Coulomb waveform fit x flap-mode "
                              f"inertia x omega_n^2 / eq. 27 normal force; {how}; "
                              + ", ".join(f"{a.row.get('run_id')} {a.mu:.4g} at "
                                          f"{_ringdown_rpm(a.row):g} rpm" for a in ok))
            bad = [a for a in group if a.exclusion]
            if bad:
                row["details"] += "; left out: " + "; ".join(
                    f"{a.row.get('run_id')}: {a.exclusion}" for a in bad)
        out.append(row)
    okz = [a for a in analysed if not a.exclusion and math.isfinite(a.zeta_model)]
    zrow = {"campaign": campaign, "parameter": "zeta", "method": method, "n": len(okz),
            "value": math.nan, "ci_low": math.nan, "ci_high": math.nan, "identifiable": False,
            "status": "ok", "reason": "", "details": ""}
    if not okz:
        zrow["status"] = "no_data"
        zrow["reason"] = "no usable loaded ring-down"
    else:
        z, u, how = _combine([a.zeta_model for a in okz], [a.zeta_model_std for a in okz])
        zrow.update(value=z, ci_low=z - z95 * u, ci_high=z + z95 * u,
                    identifiable=math.isfinite(u))
        zrow["details"] = (f"modal zeta of the model whose flap mode decays as fitted; {how}; "
                           "decay zeta " + ", ".join(f"{a.zeta_decay:.4g}" for a in okz))
    out.append(zrow)
    return out, points


# --------------------------------------------------------------------------------------------
# One campaign, the gathered table, the identified rotor
# --------------------------------------------------------------------------------------------

def _mu_point_rows(campaign: str, fits: Sequence[MuFit]) -> list[dict]:
    out = []
    for f in fits:
        for p in f.points:
            amp = p.model_amplitude
            out.append(_point_row(
                campaign, p.row, "response", parameter=f.parameter, bearing=p.bearing,
                used=not p.exclusion and math.isfinite(f.value), exclusion=p.exclusion,
                measured_amplitude_deg=math.degrees(p.measured) if math.isfinite(p.measured)
                else None,
                model_amplitude_deg=math.degrees(amp) if math.isfinite(amp) else None,
                residual_pct=100 * (amp / p.measured - 1) if math.isfinite(amp)
                and math.isfinite(p.measured) else None,
                dlnA_dlnmu=p.sensitivity, dlnA_dlnzeta=p.sensitivity_zeta,
                time_elements=p.response.fine_elements if p.response else None))
    return out


def _failed(campaign: str, parameter: str, method: str, exc: Exception) -> dict[str, Any]:
    return {"campaign": campaign, "parameter": parameter, "method": method, "n": 0,
            "value": math.nan, "ci_low": math.nan, "ci_high": math.nan, "identifiable": False,
            "status": "failed", "reason": str(exc), "details": ""}


def identify_campaign(campaign_dir: str | Path, processed_dir: str | Path,
                      out_dir: str | Path | None = None,
                      threshold: float = SENSITIVITY_THRESHOLD,
                      mu_range: tuple[float, float] = MU_RANGE) -> list[dict[str, Any]]:
    """Identify ζ and μ of one campaign and write its ``identified.csv`` and point table.

    Parameters
    ----------
    campaign_dir : path
        ``data/raw/<campaign>`` (its ``campaign.yaml``: facility and rotor).  The campaign's
        name in the outputs is the folder's name.
    processed_dir : path
        ``data/processed/<campaign>``: ``test_points.csv``, ``ringdowns.csv`` and the
        calibrated ring-down records ``records/<run_id>.h5`` are read from it.
    out_dir : path, optional
        Where ``identified.csv`` and ``identification_points.csv`` are written (default:
        ``processed_dir``).
    threshold : float
        Sensitivity below which a test point is left out of the μ fit.
    mu_range : (float, float)
        Search range of μ.

    Returns
    -------
    list of dict
        The rows of ``identified.csv``: ``zeta`` (bench and loaded ring-downs) and
        ``mu_no_bearing``/``mu_bearing`` (forced responses, loaded ring-downs), each with its
        status.

    Raises
    ------
    ConfigError
        If ``campaign.yaml`` or the rotor it names is invalid.
    """
    folder = Path(campaign_dir)
    name = folder.name
    camp = load_campaign(folder)
    problems = rotor_problems(camp)     # a rotor file outside the campaign, unsafe or invalid
    if problems:
        raise ConfigError("; ".join(str(p) for p in problems))
    rotor = load_rotor(rotor_file(camp))
    facility = camp.data["facility"]
    processed = Path(processed_dir)
    records = processed / "records"
    rd_rows = read_csv(processed / "ringdowns.csv") if (processed / "ringdowns.csv").is_file() \
        else []
    tp_rows = read_csv(processed / "test_points.csv") \
        if (processed / "test_points.csv").is_file() else []
    rows: list[dict[str, Any]] = []
    points: list[dict[str, Any]] = []
    zeta_row, zeta_points = identify_zeta(rd_rows, name, records)
    rows.append(zeta_row)
    points += zeta_points
    try:
        loaded_rows, loaded_points = identify_loaded_ringdowns(rotor, rd_rows, facility, name,
                                                               records)
    except SmartrotorError as exc:
        loaded_rows, loaded_points = [_failed(name, "mu", METHODS["loaded_ringdown"], exc)], []
    zeta = None
    best = identified_values([zeta_row, *loaded_rows]).get("zeta")
    if best is not None:
        zeta = (best["value"], (best["ci_high"] - best["ci_low"])
                / (2 * special.ndtri(0.5 + CONFIDENCE / 2)), best["method"])
    try:
        fits = _fit_groups(rotor, tp_rows, facility, zeta, mu_range, threshold)
        rows += [f.row(name) for f in fits]
        points += _mu_point_rows(name, fits)
        if not fits:
            rows.append({**_failed(name, "mu_" + ("bearing" if rotor.friction.bearing_installed
                                                  else "no_bearing"),
                                   METHODS["forced_response"], InputError("")),
                         "status": "no_data", "reason": "no response test points"
                         + ("" if tp_rows else " (test_points.csv empty or missing)")})
    except SmartrotorError as exc:
        rows.append(_failed(name, "mu", METHODS["forced_response"], exc))
    rows += loaded_rows
    points += loaded_points
    out = Path(out_dir) if out_dir is not None else processed
    write_csv(out / IDENTIFIED_FILE, COLUMNS, rows)
    write_csv(out / POINTS_FILE, POINT_COLUMNS, points)
    return rows


def gather_identified(identified_files: Iterable[str | Path],
                      out_csv: str | Path) -> list[dict[str, Any]]:
    """Write ``identified_parameters.csv``: the rows of every campaign's ``identified.csv``.

    A missing or unreadable file gets a ``failed`` row naming it (campaign: its folder name),
    so no campaign vanishes silently.
    """
    rows: list[dict[str, Any]] = []
    for path in identified_files:
        path = Path(path)
        try:
            table = read_csv(path)
        except (OSError, SmartrotorError) as exc:
            table = None
            message = f"{path}: cannot read ({exc})"
        if not path.is_file():
            table, message = None, f"{path}: no such file"
        if table is None:
            rows.append(_failed(path.parent.name, "", "", InputError(message)))
            continue
        rows.extend({c: r.get(c) for c in COLUMNS} for r in table)
    write_csv(out_csv, COLUMNS, rows)
    return rows


def identify_all(campaigns: Sequence[tuple[str | Path, str | Path]],
                 out_csv: str | Path) -> list[dict[str, Any]]:
    """Identify every campaign ``(raw folder, processed folder)`` and gather the table.

    A campaign whose identification fails gets a row with the error, so nothing vanishes.
    """
    files = []
    for raw, processed in campaigns:
        try:
            identify_campaign(raw, processed)
        except SmartrotorError as exc:
            write_csv(Path(processed) / IDENTIFIED_FILE, COLUMNS,
                      [_failed(Path(raw).name, "", "", exc)])
        files.append(Path(processed) / IDENTIFIED_FILE)
    return gather_identified(files, out_csv)


def write_identified(rows: Sequence[Mapping[str, Any]], path: str | Path) -> Path:
    """Write rows of identified parameters (``identified.csv`` columns) atomically."""
    return write_csv(path, COLUMNS, rows)


_KEYS = {"zeta": "damping.actuator_modal_damping", "mu_no_bearing": "friction.mu_no_bearing",
         "mu_bearing": "friction.mu_bearing"}


def identified_values(rows: Iterable[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Return the identified value of each parameter the model uses (rows of ``identified.csv``).

    Per parameter, of the rows that are ``ok`` and identifiable, the one with the narrowest
    95 % interval (e.g. μ from the forced responses or from the loaded ring-downs, ζ from the
    bench or the loaded ring-downs).

    Returns
    -------
    dict
        ``parameter -> row`` (value, interval and method as numbers and text).
    """
    table: dict[tuple[str, str], Mapping[str, Any]] = {}
    for r in rows:
        ok = str(r.get("status")) == "ok" and yes_no(r.get("identifiable")) is True
        if ok and csv_number(r, "value") is not None:
            table[(str(r.get("parameter")), str(r.get("method")))] = r
    out = {}
    for parameter in _KEYS:
        found = [r for (p, _), r in table.items() if p == parameter]
        if not found:
            continue

        def width(r: Mapping[str, Any]) -> float:
            lo_, hi_ = csv_number(r, "ci_low"), csv_number(r, "ci_high")
            return hi_ - lo_ if lo_ is not None and hi_ is not None else math.inf

        r = min(found, key=width)
        out[parameter] = {"value": csv_number(r, "value"), "ci_low": csv_number(r, "ci_low"),
                          "ci_high": csv_number(r, "ci_high"), "method": str(r.get("method")),
                          "campaign": r.get("campaign")}
    return out


def identified_rotor(rotor: Rotor, rows: Iterable[Mapping[str, Any]]) -> tuple[Rotor, dict]:
    """Return the rotor with the identified ζ and μ (the others as configured).

    Returns
    -------
    rotor : Rotor
    values : dict
        :func:`identified_values` (empty: nothing identified, ``rotor`` unchanged).
    """
    values = identified_values(rows)
    changes = {_KEYS[k]: v["value"] for k, v in values.items()}
    return (rotor.with_values(**changes) if changes else rotor), values


def write_identified_rotor(rotor_path: str | Path, rows: Iterable[Mapping[str, Any]],
                           out: str | Path, campaign: str,
                           date: _dt.date | None = None) -> Path:
    """Write a rotor YAML file with the identified ζ and μ (``source: identified``).

    The other values are those of ``rotor_path``, unchanged (YAML comments are not kept); each
    identified value's note names the campaign, the date, the method and the 95 % interval.
    The file is checked by loading it (:func:`smartrotor.config.load_rotor`).

    Raises
    ------
    InputError
        If nothing was identified (no file is written).
    """
    import yaml

    values = identified_values(rows)
    if not values:
        raise InputError(f"campaign {campaign!r}: no parameter identified, no rotor file "
                         "written")
    date = date or _dt.date.today()
    data = yaml.load(Path(rotor_path).read_text(encoding="utf8"), Loader=safe_loader())
    for parameter, v in values.items():
        section, key = _KEYS[parameter].split(".")
        data[section][key] = {
            "value": float(f"{v['value']:.6g}"), "unit": "", "source": "identified",
            "note": (f"identified from campaign {campaign} on {date.isoformat()} "
                     f"({v['method']}; 95 % interval {v['ci_low']:.4g} to {v['ci_high']:.4g}) "
                     f"by smartrotor identify")}
    data["description"] = (str(data.get("description", "")).strip()
                           + f" Identified parameters from campaign {campaign} "
                             f"({date.isoformat()}).")
    header = (f"# Rotor {data.get('name')} with the parameters identified from campaign "
              f"{campaign} on {date.isoformat()}\n# (smartrotor identify --write-rotor; other "
              f"values from {Path(rotor_path).name}).\n")
    text = header + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)
    path = atomic_write_text(Path(out), text)
    load_rotor(path)
    return path
