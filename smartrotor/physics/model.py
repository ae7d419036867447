"""The one entry point of the physics: ``predict(rotor, condition) -> Prediction``.

A prediction assembles the coupled actuator-flap-rotor system for one test point
(:mod:`smartrotor.physics.coupled`), solves its periodic response by finite elements in time
(:mod:`smartrotor.physics.solve.fet`; or the time-marching reference), and recovers the flap
deflection, the blade tip twist and the root loads by force summation
(:mod:`smartrotor.physics.hubloads`).

Conventions: amplitudes are of the first harmonic of the excitation period (for a pure sine
drive the half peak-to-peak); phases are of that harmonic relative to the drive signal
``S = sqrt(2) V_rms sin(2 pi f t)``, positive when the response leads the drive, in (-180, 180].
"""

from __future__ import annotations

import cmath
import math
import multiprocessing
import warnings
from collections import OrderedDict
from collections.abc import Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import InputError
from smartrotor.physics._blas import single_threaded
from smartrotor.physics.aero.hover import HoverTrim, hover_aero, steady_hover
from smartrotor.physics.condition import Condition, Overrides, operating_point
from smartrotor.physics.coupled import CoupledModel, assemble, model_key, stability
from smartrotor.physics.hubloads import LoadRows, load_rows
from smartrotor.physics.solve import SOLVERS
from smartrotor.physics.solve.fet import solve_periodic
from smartrotor.physics.solve.marching import solve_marching
from smartrotor.physics.structure.blade import interpolation
from smartrotor.units import METRE_PER_MIL, rad_s_to_rpm


@dataclass(frozen=True)
class Prediction:
    """Result of one prediction (attributes named as the JSON keys of ``smartrotor predict``).

    ``stable`` is False if the linear coupled system has a growing mode (flutter,
    ``max_growth_rate_1_per_s`` > 0) or the periodic solution with friction is unstable
    (``periodic_orbit_stable`` False); either way the response would not be observed.
    ``flap_phase_deg`` is NaN (JSON null, a blank CSV cell) when hinge friction holds the flap
    for the whole cycle: its amplitude is then round-off (~1e-16 deg) and has no phase.
    ``within_model_range`` is False, with the reason in ``model_range_note``, where the answer
    lies beyond what the model's assumptions carry: a flap beyond :data:`MAX_FLAP_DEG` (the
    linkage kinematics and the flap aerodynamics are small-angle) or blade sections beyond
    :data:`MAX_SECTION_LIFT_COEFFICIENT` (the blade aerodynamics are linear: no stall).
    """

    flap_amplitude_deg: float
    flap_phase_deg: float
    flap_half_peak_to_peak_deg: float
    steady_thrust_per_blade_N: float
    root_vertical_shear_amplitude_N: float
    root_vertical_shear_phase_deg: float
    root_flap_moment_amplitude_Nm: float
    root_torque_amplitude_Nm: float
    thrust_amplitude_N: float
    tip_twist_amplitude_deg: float
    tip_twist_phase_deg: float
    friction_moment_Nm: float
    excitation_hz: float
    rpm: float
    environment: str
    converged: bool
    stable: bool
    periodic_orbit_stable: bool
    within_model_range: bool
    model_range_note: str
    max_growth_rate_1_per_s: float
    least_stable_mode_hz: float
    solver: str
    time_elements: int
    newton_iterations: int
    actuator_hz: list[float] = field(default_factory=list)
    blade_per_rev: list[float] = field(default_factory=list)
    parameters: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping (JSON-ready)."""
        return asdict(self)


#: the largest flap deflection (half peak-to-peak) within the model's range [deg]: the linkage
#: turns the bender tip's stroke into flap rotation as delta = d tan(theta) (taken linear: 10 %
#: off at 30 deg) and the flap's aerodynamics are those of small deflections; beyond it a
#: prediction (92 deg at a Froude resonance, found by fuzzing) says the drive is too strong for
#: the model, not where the flap would go (a real linkage and flap have stops).  Assumed.
MAX_FLAP_DEG = 30.0
#: the largest steady section lift coefficient within the blade model's range: its lift is
#: linear in the angle of attack (no stall).  NACA 0012 at model-rotor Reynolds numbers
#: (2-5e5) reaches c_l,max of about 1.0 (Sheldahl & Klimas 1981, SAND80-2114, Re = 3.6e5);
#: 30 deg collective gave c_l of 2-3 as ok (found by fuzzing).  Assumed.
MAX_SECTION_LIFT_COEFFICIENT = 1.0


def stall_note(model: CoupledModel, trim: HoverTrim | None) -> str:
    """Why a model's steady trim lies beyond its linear blade lift ("" if it does not).

    Parameters
    ----------
    model : CoupledModel
    trim : HoverTrim or None
        The steady hover trim (None at rest or in still air).
    """
    if trim is None or not trim.radii.size:
        return ""
    rot, cond = model.rotor, model.condition
    dynamic = 0.5 * model.atmosphere.density * (cond.omega * trim.radii) ** 2 * rot.rotor.chord
    cl = np.abs(trim.lift) / np.maximum(dynamic, 1e-300)
    worst = int(np.argmax(cl))
    if cl[worst] <= MAX_SECTION_LIFT_COEFFICIENT:
        return ""
    return (f"steady section lift coefficient {cl[worst]:.3g} at "
            f"{trim.radii[worst] / rot.rotor.radius:.2f}R beyond "
            f"{MAX_SECTION_LIFT_COEFFICIENT:g}: the blade would stall (the model's blade lift is "
            "linear)")


def model_range_note(flap_half_pp_deg: float, stall: str) -> str:
    """Why a prediction lies beyond the model's range ("" if it does not).

    Parameters
    ----------
    flap_half_pp_deg : float
        Predicted flap half peak-to-peak [deg].
    stall : str
        The model's :func:`stall_note` (kept in its workspace: it depends on the trim alone).
    """
    notes = [stall] if stall else []
    if flap_half_pp_deg > MAX_FLAP_DEG:
        notes.insert(0, f"flap +-{flap_half_pp_deg:.3g} deg beyond the +-{MAX_FLAP_DEG:g} deg "
                        "of the model's small-angle linkage and flap aerodynamics")
    return "; ".join(notes)


def _phase_deg(c: complex, ref: complex) -> float:
    ang = math.degrees(cmath.phase(c) - cmath.phase(ref))
    return float((ang + 180.0) % 360.0 - 180.0) if ang != 180.0 else 180.0


def solve_model(model: CoupledModel, solver: str = "fet"):
    """Periodic solution of an assembled model with the chosen solver.

    The time-marching reference integrates from rest until the response repeats; an unstable
    (fluttering) system has no such state, so it is then stopped after 40 periods and reported
    as not converged instead of running for minutes.
    """
    if solver == "fet":
        an = model.rotor.analysis
        return solve_periodic(model.system, an.n_time_elements, an.time_element_order,
                              workspace=model.workspace.fet)
    if solver == "time-marching":
        fet = solve_periodic(model.system) if model.system.friction else None
        eps = fet.friction_eps if fet is not None else None
        unstable = stability(model.system)[0] > 0
        return solve_marching(model.system, friction_eps=eps,
                              max_periods=40 if unstable else 400)
    raise InputError(f"solver must be one of {', '.join(SOLVERS)} (got {solver!r})")


class ModelCache:
    """Assembled coupled models kept between predictions (least recently used dropped first).

    A Rotor is immutable, so what is assembled from it (blade and actuator models, modal
    reduction, aerodynamic matrices, trim, factorised FET operators) stays valid while it lives.
    Models are keyed by the rotor object, the overrides and the condition's
    :meth:`~smartrotor.physics.condition.Condition.structure_key`: points that differ only in
    the drive share one model (:meth:`~smartrotor.physics.coupled.CoupledModel.with_drive`).
    Each entry holds its rotor, so a rotor's identity cannot be recycled while it is cached.

    Parameters
    ----------
    max_models : int
        Models kept (a model with its FET operators is a few MB).
    """

    def __init__(self, max_models: int = 32) -> None:
        self.max_models = max_models
        self._models: OrderedDict[tuple, tuple[Rotor, CoupledModel]] = OrderedDict()

    def __len__(self) -> int:
        return len(self._models)

    def clear(self) -> None:
        """Forget every model."""
        self._models.clear()

    def model(self, rotor: Rotor, overrides: Overrides, condition: Condition) -> CoupledModel:
        """Return the model of ``rotor`` with ``overrides`` at ``condition`` (assembled once)."""
        key = (id(rotor), overrides, model_key(rotor, condition))
        entry = self._models.get(key)
        if entry is not None and entry[0] is rotor:
            self._models.move_to_end(key)
            return entry[1].with_drive(condition)
        model = assemble(overrides.apply(rotor), condition)
        self._models[key] = (rotor, model)
        while len(self._models) > self.max_models:
            self._models.popitem(last=False)
        return model


#: the cache :func:`predict` uses unless given one (see :func:`clear_cache`)
DEFAULT_CACHE = ModelCache()


def clear_cache() -> None:
    """Forget the models :func:`predict` keeps between calls by default."""
    DEFAULT_CACHE.clear()


@single_threaded
def predict(rotor: Rotor | str, condition: Condition | None = None,
            overrides: Overrides | None = None, *, solver: str = "fet",
            cache: ModelCache | None = None, **point: Any) -> Prediction:
    """Predict the coupled response at one test point.

    Give the point either as a typed :class:`~smartrotor.physics.condition.Condition` (SI)
    with optional :class:`~smartrotor.physics.condition.Overrides`, or as keywords in the units
    of a run sheet, e.g. ``predict("mach", rpm=2000, harmonic=4, voltage_rms=95, ac_bias=3)``.

    Parameters
    ----------
    rotor : Rotor or str
        Configuration or bundled name (``froude``, ``mach``) or YAML path.
    condition : Condition, optional
        The operating condition (SI units).
    overrides : Overrides, optional
        Configuration values replaced for this prediction (with ``condition``).
    solver : {"fet", "time-marching"}
        Finite elements in time (default) or the time-marching reference.
    cache : ModelCache, optional
        Where assembled models are kept between calls (default: :data:`DEFAULT_CACHE`);
        ``ModelCache()`` for a cold prediction.  The result does not depend on it.
    **point
        Keywords of :func:`smartrotor.physics.condition.operating_point` instead of
        ``condition`` and ``overrides``: ``rpm`` [rpm], ``excitation_hz`` [Hz] or ``harmonic``
        [per rev], ``voltage_rms`` [V], ``ac_bias``, ``collective_deg`` [deg], ``environment``,
        ``pressure_mbar`` [mbar], ``bearing``, ``coupling``, ``flap_loads``, ``mu``, ``zeta``,
        ``linkage_mil`` [mil], ``mass_balanced``.

    Returns
    -------
    Prediction
        ``converged`` False (with a ``RuntimeWarning``) if the solution did not converge.

    Raises
    ------
    InputError
        For a point out of range, both or neither of ``condition`` and keywords, or an unknown
        solver.
    """
    base = load_rotor(rotor)
    if condition is None:
        if overrides is not None:
            raise InputError("overrides go with a condition; with keywords give mu, zeta, "
                             "linkage_mil, mass_balanced instead")
        if not point:
            raise InputError("give a condition or the keywords of a test point (rpm, ...)")
        condition, overrides = operating_point(base, **point)
    elif point:
        raise InputError(f"give a condition or keywords, not both (got {sorted(point)})")
    overrides = Overrides() if overrides is None else overrides
    if solver not in SOLVERS:
        raise InputError(f"solver must be one of {', '.join(SOLVERS)} (got {solver!r})")
    model = (DEFAULT_CACHE if cache is None else cache).model(base, overrides, condition)
    sol = solve_model(model, solver)
    return _prediction(model, sol, solver)


def hover_trim_and_rows(model: CoupledModel) -> tuple[HoverTrim | None, LoadRows]:
    """Steady hover trim (None at 0 rpm or in still air) and the hub-load rows of a model.

    Both depend on the blade, collective and atmosphere only, so they are kept in the model's
    workspace and shared by every drive of the same assembled model.
    """
    ws = model.workspace
    if ws.trim_rows is None:
        cond = model.condition
        trim = None
        if cond.omega > 0 and model.atmosphere.density > 0:
            trim = steady_hover(model.blade, hover_aero(model.rotor), cond.collective,
                                model.atmosphere)
        ws.trim_rows = (trim, load_rows(model, trim))
        ws.stall_note = stall_note(model, trim)
    return ws.trim_rows


def _prediction(model: CoupledModel, sol, solver: str) -> Prediction:
    rot, cond = model.rotor, model.condition
    omega_exc = 2 * math.pi * cond.excitation_hz
    q1 = sol.harmonic("q", 1)
    x1 = sol.harmonic("x", 1) if model.system.m else np.zeros(0)
    delta1 = model.delta_row @ q1
    drive_ref = -1j  # S = A sin(wt) = Re(-i A e^{iwt})

    trim, rows = hover_trim_and_rows(model)
    thrust = trim.thrust_per_blade if trim is not None else 0.0
    trim_ok = trim.converged if trim is not None else True
    loads = rows.harmonic(q1, x1, omega_exc)
    ws = model.workspace
    if ws.tip_twist_row is None:
        ws.tip_twist_row = interpolation(model.blade, rot.rotor.radius).phi @ model.blade_shapes
    twist1 = ws.tip_twist_row @ q1[model.n_actuator:]

    # 721 samples of the period (both ends) for the half peak-to-peak
    delta_t = (sol.sample(721, model.delta_row) if hasattr(sol, "sample")
               else sol.q @ model.delta_row)
    converged = bool(sol.converged and trim_ok)
    if not converged:
        warnings.warn("prediction did not converge; see Prediction.converged", RuntimeWarning,
                      stacklevel=3)
    if model.workspace.stability is None:
        model.workspace.stability = stability(model.system)
    growth, mode_hz = model.workspace.stability
    if growth > 0:
        warnings.warn(f"the coupled system is unstable (flutter): a mode at {mode_hz:.4g} Hz grows "
                      f"at {growth:.3g} 1/s; the periodic response would not be observed",
                      RuntimeWarning, stacklevel=3)
    orbit_stable = bool(getattr(sol, "orbit_stable", True))
    mesh = getattr(sol, "mesh", None)
    half_pp = math.degrees(0.5 * (delta_t.max() - delta_t.min()))
    note = model_range_note(half_pp, ws.stall_note or "")
    if note:
        warnings.warn(f"the prediction lies beyond the model's range: {note}", RuntimeWarning,
                      stacklevel=3)
    return Prediction(
        flap_amplitude_deg=math.degrees(abs(delta1)),
        flap_phase_deg=math.nan if getattr(sol, "stuck", False) else _phase_deg(delta1,
                                                                                drive_ref),
        flap_half_peak_to_peak_deg=half_pp,
        steady_thrust_per_blade_N=float(thrust),
        root_vertical_shear_amplitude_N=float(abs(loads[0])),
        root_vertical_shear_phase_deg=_phase_deg(loads[0], drive_ref),
        root_flap_moment_amplitude_Nm=float(abs(loads[1])),
        root_torque_amplitude_Nm=float(abs(loads[2])),
        thrust_amplitude_N=float(rot.rotor.n_blades * abs(loads[0])),
        tip_twist_amplitude_deg=math.degrees(abs(twist1)),
        tip_twist_phase_deg=_phase_deg(twist1, drive_ref) if abs(twist1) > 0 else 0.0,
        friction_moment_Nm=model.friction_magnitude,
        excitation_hz=cond.excitation_hz,
        rpm=rad_s_to_rpm(cond.omega),
        environment=cond.environment,
        converged=converged,
        stable=bool(growth <= 0 and orbit_stable),
        periodic_orbit_stable=orbit_stable,
        within_model_range=not note,
        model_range_note=note,
        max_growth_rate_1_per_s=growth,
        least_stable_mode_hz=mode_hz,
        solver=solver,
        time_elements=mesh.n_elements if mesh is not None else 0,
        newton_iterations=getattr(sol, "iterations", 0),
        actuator_hz=[float(v) for v in model.actuator_hz],
        blade_per_rev=[float(v) for v in model.blade_per_rev],
        parameters=_parameters(rot, cond),
    )


def _parameters(rot: Rotor, cond: Condition) -> dict[str, Any]:
    bearing = rot.friction.bearing_installed if cond.bearing is None else cond.bearing
    return {
        "rotor": rot.name,
        "voltage_rms_V": cond.voltage_rms,
        "ac_bias": cond.ac_bias,
        "collective_deg": math.degrees(cond.collective),
        "bearing": bool(bearing),
        "mu": rot.friction.mu_bearing if bearing else rot.friction.mu_no_bearing,
        "zeta": rot.damping.actuator_modal_damping,
        "linkage_mil": rot.bender.linkage_arm / METRE_PER_MIL,
        "coupling": cond.coupling,
        "flap_loads": cond.flap_loads,
        "mass_balanced": rot.flap.cg_aft_of_hinge == 0.0,
    }


@single_threaded
def predict_sweep(rotor: Rotor | str, points: Iterable[Mapping[str, Any] | Condition],
                  n_jobs: int = 1, **common: Any) -> list[Prediction]:
    """Predict many test points, reusing the assembled matrices between them.

    Points that share the rotor speed, collective, environment and switches reuse the blade and
    actuator models, the modal reduction, the aerodynamic matrices and the steady trim; only the
    drive and the periodic solution are recomputed.

    Parameters
    ----------
    rotor : Rotor or str
    points : iterable of mapping or Condition
        Per point, the keywords of :func:`predict` (e.g. ``{"rpm": 900, "harmonic": 3}``) or a
        :class:`~smartrotor.physics.condition.Condition`.
    n_jobs : int
        Worker processes (default 1: in this process).  With more, the points are split into
        contiguous chunks (neighbours share assembled models) solved in forked processes; the
        results are those of the serial sweep (every prediction is independent of the cache).
    **common
        Keywords shared by all points (with mapping points) or :func:`predict`'s ``overrides``
        and ``solver`` (with conditions).
    """
    base = load_rotor(rotor)
    pts = [p if isinstance(p, Condition) else {**common, **dict(p)} for p in points]
    if not isinstance(n_jobs, int) or n_jobs < 1:
        raise InputError(f"n_jobs must be a positive integer (got {n_jobs!r})")
    n_jobs = min(n_jobs, len(pts) // 2) if len(pts) >= 4 else 1
    if n_jobs > 1 and "fork" in multiprocessing.get_all_start_methods():
        bounds = np.linspace(0, len(pts), n_jobs + 1).round().astype(int)
        chunks = [pts[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
        context = multiprocessing.get_context("fork")
        # with fork the rotor reaches the workers by inheritance, not by pickling
        with ProcessPoolExecutor(n_jobs, mp_context=context, initializer=_set_worker_rotor,
                                 initargs=(base, common)) as ex:
            parts = list(ex.map(_sweep_chunk, chunks))
        return [p for part in parts for p in part]
    return _sweep_points(base, pts, common)


def _sweep_points(rotor: Rotor, points: list, common: Mapping[str, Any]) -> list[Prediction]:
    cache = ModelCache()
    out = []
    for p in points:
        if isinstance(p, Condition):
            out.append(predict(rotor, p, common.get("overrides"),
                               solver=common.get("solver", "fet"), cache=cache))
        else:
            out.append(predict(rotor, cache=cache, **p))
    return out


_WORKER: tuple[Rotor, Mapping[str, Any]] | None = None


def _set_worker_rotor(rotor: Rotor, common: Mapping[str, Any]) -> None:
    global _WORKER
    _WORKER = (rotor, common)


def _sweep_chunk(points: list) -> list[Prediction]:
    assert _WORKER is not None
    return _sweep_points(_WORKER[0], points, _WORKER[1])
