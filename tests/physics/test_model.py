"""The coupled model end to end: calibration items, verification against time marching and exact
harmonic solutions, conventions and errors.

References: the paper's calibration set (Koratkar & Chopra 2000; published-results.md C1, C2, C7,
C8, C9 -- the configurations were tuned to these, so these tests guard the calibration), the
time-marching integration of the same equations (scipy Radau), and the exact frequency-domain
solution of the linear coupled system.
"""

import math
import warnings

import numpy as np
import pytest

from smartrotor.config import load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.condition import Overrides, operating_point
from smartrotor.physics.coupled import assemble
from smartrotor.physics.model import ModelCache, _prediction, predict, predict_sweep
from smartrotor.physics.solve.fet import solve_periodic
from smartrotor.physics.solve.marching import solve_marching


def point(rotor, *args, **kw):
    """The condition of a test point given in run-sheet units (no overrides)."""
    condition, overrides = operating_point(rotor, *args, **kw)
    assert overrides == Overrides()
    return condition


def quiet(**kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return predict(**kwargs)


# ---- calibration set (half peak-to-peak, the paper's "+-")

def test_c1_froude_bench_amplitude(froude):
    p = quiet(rotor=froude, rpm=0, excitation_hz=15)
    assert p.flap_half_peak_to_peak_deg == pytest.approx(10.0, rel=0.10)


def test_c2_froude_900rpm_amplitude(froude):
    p = quiet(rotor=froude, rpm=900, excitation_hz=15)
    assert p.converged
    assert p.flap_half_peak_to_peak_deg == pytest.approx(4.0, rel=0.10)


@pytest.mark.slow
def test_c7_c8_c9_mach_vacuum_without_bearing(mach):
    kw = dict(rotor=mach, excitation_hz=10, environment="vacuum", bearing=False, ac_bias=3)
    c7 = quiet(rpm=0, **kw).flap_half_peak_to_peak_deg
    c8 = quiet(rpm=900, **kw).flap_half_peak_to_peak_deg
    c9 = quiet(rpm=2000, **kw)
    assert c7 == pytest.approx(10.0, rel=0.10)
    assert c8 >= 0.85 * c7                       # "no significant loss up to 900 rpm"
    assert c9.converged
    assert c9.flap_half_peak_to_peak_deg == pytest.approx(3.2, rel=0.10)


# ---- verification: FET against time marching of the same equations (with friction)

def _fet_and_marching(rotor, **kw):
    cond = point(rotor, **kw)
    model = assemble(rotor, cond)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        fet = solve_periodic(model.system)
        # rtol 1e-6 gives the periodic state of rtol 1e-8 to 9 significant digits (Mach vacuum
        # 10 Hz and Froude 3/rev, equal numbers of periods), 2-3x faster; the comparison is 5e-3
        march = solve_marching(model.system, friction_eps=fet.friction_eps, rtol=1e-6,
                               atol=1e-10, periodic_tol=1e-6, max_periods=400)
    assert fet.converged and march.converged
    return _prediction(model, fet, "fet"), _prediction(model, march, "time-marching"), model


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, kw",
    [
        ("mach", dict(rpm=2000, excitation_hz=10, environment="vacuum", bearing=False,
                      ac_bias=3)),
        ("mach", dict(rpm=2000, harmonic=4, collective_deg=6, ac_bias=3)),
    ],
)
def test_fet_matches_time_marching(name, kw):
    rotor = load_rotor(name)
    fet, march, model = _fet_and_marching(rotor, **kw)
    assert model.friction_magnitude > 0
    assert fet.flap_amplitude_deg == pytest.approx(march.flap_amplitude_deg, rel=5e-3)
    assert fet.root_vertical_shear_amplitude_N == pytest.approx(
        march.root_vertical_shear_amplitude_N, rel=5e-3)


@pytest.mark.slow
def test_fet_matches_time_marching_froude_hover_3rev(froude):
    # Reference: Radau time marching of the same equations from rest.  With the first model form
    # the half-wave-symmetric FET solution (odd harmonics only) was unstable here (stick-slip
    # excited the lightly damped 97-Hz coupled mode at 2/rev) and FET had to find the branch
    # with a 2nd harmonic (fet.switch_branch); since issue 14 that mode is damped and the
    # symmetric solution is the stable one. Either way FET must agree with marching.
    fet, march, model = _fet_and_marching(froude, rpm=900, harmonic=3, collective_deg=6)
    assert model.friction_magnitude > 0
    assert fet.stable and fet.periodic_orbit_stable
    assert fet.flap_amplitude_deg == pytest.approx(march.flap_amplitude_deg, rel=5e-3)
    assert fet.root_vertical_shear_amplitude_N == pytest.approx(
        march.root_vertical_shear_amplitude_N, rel=5e-3)


def test_unstable_system_is_reported_by_predict(froude):
    # the flutter of the thin-airfoil model form (tests/physics/test_coupled.py) reaches the
    # prediction: Prediction.stable is False and a RuntimeWarning is raised; the configured rotor
    # is stable (stability is a check, docs/calibration.md)
    old = froude.with_values(**{"flap.load_effectiveness": 1.0,
                                "analysis.flap_indicial": "compressible",
                                "analysis.blade_compressibility": False,
                                "analysis.blade_apparent_mass": False,
                                "blade.polar_inertia": 5.7e-5,
                                "blade.mass_radius_chordwise": 0.015,
                                "blade.torsion_stiffness": 5.84,
                                "bender.width_root": 0.0254, "bender.width_tip": 0.0254})
    with pytest.warns(RuntimeWarning, match="unstable"):
        p = predict(old, rpm=900, harmonic=2, collective_deg=6)
    assert p.stable is False and p.max_growth_rate_1_per_s > 0
    assert quiet(rotor=froude, rpm=900, harmonic=2, collective_deg=6).stable is True


def test_linear_coupled_fet_matches_exact_harmonic_solution(mach):
    # no friction, pure sine drive: the periodic response is exactly the frequency response
    model = assemble(mach, point(mach, 2000, excitation_hz=10, ac_bias=1,
                                               environment="hover"))
    sys = model.system
    import dataclasses

    sys = dataclasses.replace(sys, friction=())
    sol = solve_periodic(sys)
    w = 2 * math.pi / sys.period
    amp = math.sqrt(2) * 95.0
    f1 = -1j * amp * (model.piezo_load[0] + model.piezo_load[1])   # S1 = S2 = S = A sin wt
    xq = np.linalg.solve(1j * w * np.eye(sys.m) - sys.A, sys.Bq + 1j * w * sys.Bv)
    exact = np.linalg.solve(sys.K - w**2 * sys.M + 1j * w * sys.C - sys.G @ xq, f1)
    fet = sol.harmonic("q", 1)
    assert np.max(np.abs(fet - exact)) / np.max(np.abs(exact)) < 1e-5


# ---- conventions, switches, sweeps, errors

def test_non_whole_harmonic_excitation_in_vacuum(mach):
    # 10 Hz at 2000 rpm is 0.3/rev: the period is that of the excitation
    p = quiet(rotor=mach, rpm=2000, excitation_hz=10, environment="vacuum", mu=0)
    assert p.converged and p.excitation_hz == 10 and p.flap_amplitude_deg > 1


def test_mass_balanced_flap_removes_imbalance_coupling(froude):
    a = quiet(rotor=froude, rpm=900, harmonic=3, collective_deg=6, mass_balanced=True)
    b = quiet(rotor=froude, rpm=900, harmonic=3, collective_deg=6, mass_balanced=True,
              coupling="aero")
    c = quiet(rotor=froude, rpm=900, harmonic=3, collective_deg=6, coupling="aero")
    # with the c.g. on the hinge only the bender mass and flap rotary inertia remain
    assert abs(a.flap_amplitude_deg / b.flap_amplitude_deg - 1) < \
        abs(quiet(rotor=froude, rpm=900, harmonic=3, collective_deg=6).flap_amplitude_deg
            / c.flap_amplitude_deg - 1)


def test_sweep_equals_single_predictions(mach):
    points = [dict(rpm=2000, excitation_hz=f, environment="vacuum", mu=0) for f in (10, 25, 40)]
    sweep = predict_sweep(mach, points)
    for point, p in zip(points, sweep, strict=True):
        single = quiet(rotor=mach, **point)
        assert p.flap_amplitude_deg == pytest.approx(single.flap_amplitude_deg, rel=1e-12)
        assert p.root_vertical_shear_amplitude_N == pytest.approx(
            single.root_vertical_shear_amplitude_N, rel=1e-12)


def test_parallel_sweep_equals_serial_sweep(mach):
    # n_jobs > 1 splits the points over forked workers; the results are the serial ones
    points = [dict(rpm=2000, excitation_hz=f, environment="vacuum", ac_bias=3)
              for f in (10, 20, 30, 40, 50, 60)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        serial = predict_sweep(mach, points)
        parallel = predict_sweep(mach, points, n_jobs=2)
    assert [p.excitation_hz for p in parallel] == [p.excitation_hz for p in serial]
    for a, b in zip(serial, parallel, strict=True):
        assert b.flap_amplitude_deg == pytest.approx(a.flap_amplitude_deg, rel=1e-10)
    with pytest.raises(InputError, match="n_jobs"):
        predict_sweep(mach, points, n_jobs=0)


def test_steady_thrust_c3(froude):
    p = quiet(rotor=froude, rpm=900, harmonic=3, collective_deg=6)
    assert p.steady_thrust_per_blade_N == pytest.approx(26.68, rel=0.10)


@pytest.mark.parametrize(
    "kw, phrase",
    [
        (dict(voltage_rms=-5), "voltage_rms"),
        (dict(excitation_hz=0.0), "excitation frequency"),
        (dict(excitation_hz=-3.0), "excitation frequency"),
        (dict(rpm=-100), "rpm"),
        (dict(coupling="sideways"), "coupling"),
        (dict(flap_loads="drag"), "flap_loads"),
        (dict(environment="space"), "environment"),
        (dict(collective_deg=45), "collective"),
        (dict(mu=-0.1), "mu"),
        (dict(zeta=1.5), "zeta"),
        (dict(linkage_mil=0), "linkage"),
        (dict(solver="magic"), "solver"),
        (dict(voltage_rms=120, ac_bias=3), "depoling"),
    ],
)
def test_bad_inputs_get_clear_errors(mach, kw, phrase):
    args = dict(rotor=mach, rpm=2000, excitation_hz=10, environment="vacuum")
    args.update(kw)
    with pytest.raises(InputError, match=phrase):
        predict(**args)


def test_package_level_entry_points(mach):
    import smartrotor

    p = smartrotor.predict(smartrotor.load_rotor("mach"), rpm=2000, excitation_hz=10,
                           voltage_rms=95, environment="vacuum", mu=0)
    assert p.parameters["ac_bias"] == 1.0           # the contract's default: a pure sine
    assert smartrotor.predict_sweep(mach, [dict(rpm=2000, excitation_hz=10, mu=0,
                                                environment="vacuum")])[0].converged


def test_exactly_one_of_frequency_and_harmonic(mach):
    with pytest.raises(InputError, match="exactly one"):
        predict(mach, rpm=2000, excitation_hz=10, harmonic=2)
    with pytest.raises(InputError, match="needs rpm > 0"):
        predict(mach, rpm=0, harmonic=2)


def test_cached_prediction_equals_cold_prediction(mach):
    # the module cache of predict (matrices, factorised FET operators, eigen-analysis) must not
    # change a result: a warm call, a cold call (empty cache) and a changed rotor
    kw = dict(rpm=2000, harmonic=4, collective_deg=6, ac_bias=3)
    warm1 = quiet(rotor=mach, **kw)
    warm2 = quiet(rotor=mach, **kw)
    cold = quiet(rotor=mach, cache=ModelCache(), **kw)
    for p in (warm2, cold):
        assert p.flap_amplitude_deg == pytest.approx(warm1.flap_amplitude_deg, rel=1e-9)
        assert p.root_vertical_shear_amplitude_N == pytest.approx(
            warm1.root_vertical_shear_amplitude_N, rel=1e-9)
    stiffer = mach.with_values(**{"bender.shim_thickness": 2 * mach.bender.shim_thickness})
    assert quiet(rotor=stiffer, **kw).flap_amplitude_deg != pytest.approx(
        warm1.flap_amplitude_deg, rel=1e-3)


def test_friction_continuation_passes_a_fold(froude):
    # regression: Froude 900 rpm, 2/rev, mu = 0.08 did not converge (the eps-continuation met a
    # fold of the solution branch between two tenfold stages); failed stages are now retried
    # with smaller steps. Reference: the solution is continuous in mu (0.07 and 0.09 bracket it)
    amps = [quiet(rotor=froude, rpm=900, excitation_hz=30, mu=mu).flap_amplitude_deg
            for mu in (0.07, 0.08, 0.09)]
    p = quiet(rotor=froude, rpm=900, excitation_hz=30, mu=0.08)
    assert p.converged and p.stable
    assert amps[0] > amps[1] > amps[2]


def test_friction_sweep_equals_cold_predictions(mach):
    # a sweep starts each point's friction iterations from its neighbour's solution (the
    # model's FET workspace); every point must equal a cold prediction (empty cache) to
    # round-off, including the mesh the refinement settles on
    points = [dict(rpm=2000, harmonic=n, voltage_rms=v, collective_deg=6, ac_bias=3)
              for n in (2, 4) for v in (20, 35, 50, 95)]
    # a point again at once and after others (the load vectors kept for a drive, fet.py)
    points += [points[-1], points[0], points[0]]
    sweep = predict_sweep(mach, points)
    for point, p in zip(points, sweep, strict=True):
        cold = quiet(rotor=mach, cache=ModelCache(), **point)
        assert p.time_elements == cold.time_elements
        for key in ("flap_amplitude_deg", "flap_half_peak_to_peak_deg",
                    "root_vertical_shear_amplitude_N", "tip_twist_amplitude_deg"):
            assert getattr(p, key) == pytest.approx(getattr(cold, key), rel=1e-9)


def test_flap_amplitude_sensitivity_to_friction_matches_central_difference(mach):
    # Mach in vacuum without the bearing (the flap sticks for much of the cycle, C9): the
    # implicit derivative of the flap's first harmonic with respect to the friction magnitude
    # (fet.magnitude_sensitivity) against the central difference of two cold solutions with
    # mu scaled by 1 +- 1e-4 (CoupledModel.with_friction, the identification's path)
    from smartrotor.physics.solve.fet import magnitude_sensitivity

    model = assemble(mach, point(mach, 2000, excitation_hz=10, environment="vacuum",
                                 bearing=False, ac_bias=3))
    mu = mach.friction.mu_no_bearing
    ws = model.workspace.fet
    sol = solve_periodic(model.system, workspace=ws)
    d_delta = model.delta_row @ magnitude_sensitivity(model.system, sol, ws)
    delta = 1e-4
    amps = []
    for s in (1 + delta, 1 - delta):
        scaled = model.with_friction(mu * s)
        assert scaled.friction_magnitude == pytest.approx(model.friction_magnitude * s,
                                                          rel=1e-12)
        cold = solve_periodic(scaled.system)              # no workspace: cold
        amps.append(model.delta_row @ cold.harmonic("q", 1))
    central = (amps[0] - amps[1]) / (2 * delta)
    assert abs(d_delta - central) < 1e-6 * abs(central)


def test_friction_results_do_not_depend_on_the_previous_point(froude):
    # Froude hover 3/rev has several periodic solutions with friction (the branch switch of
    # fet.switch_branch); the identification varies mu on one assembled model and its
    # workspace, so every mu must give the cold solve's answer (reference: solves without a
    # workspace). Started from a neighbouring mu's solution, Newton iterations reached another
    # stable 8-element solution (an 18 % larger regularisation width) and mu = 0.045 an
    # unstable one; the solver therefore starts every new set of equations the same way
    model = assemble(froude, point(froude, 900, harmonic=3, collective_deg=6))
    ws = model.workspace.fet
    for mu in (0.045, 0.055, 0.05, 0.045):
        scaled = model.with_friction(mu)
        warm = solve_periodic(scaled.system, workspace=ws)
        cold = solve_periodic(scaled.system)
        assert warm.mesh == cold.mesh and warm.orbit_stable == cold.orbit_stable
        assert warm.friction_eps[0] == pytest.approx(cold.friction_eps[0], rel=1e-12)
        a_warm = abs(model.delta_row @ warm.harmonic("q", 1))
        a_cold = abs(model.delta_row @ cold.harmonic("q", 1))
        assert a_warm == pytest.approx(a_cold, rel=1e-10)


def test_a_flap_held_for_the_whole_cycle_has_no_phase():
    # reference: the exact Coulomb solution of a joint that never slips (the flap does not
    # move, its first harmonic is round-off); a phase of round-off must not be reported
    from smartrotor.fileio import to_plain

    held = predict("mach", rpm=2000, harmonic=1, voltage_rms=10, collective_deg=6, ac_bias=3)
    moving = predict("mach", rpm=2000, harmonic=1, voltage_rms=95, collective_deg=6, ac_bias=3)
    assert held.converged and held.flap_amplitude_deg < 1e-12 * moving.flap_amplitude_deg
    assert math.isnan(held.flap_phase_deg)
    assert to_plain(held.to_dict())["flap_phase_deg"] is None        # JSON null
    assert math.isfinite(moving.flap_phase_deg)


def test_a_depoling_drive_is_refused_on_an_assembled_model(mach):
    # reference: the paper's depoling limit (sec. V.C, 140 V on a 7.5-mil sheet); a new drive of
    # an assembled model is checked with the sheets kept in its workspace, like a cold one
    cache = ModelCache()
    base = dict(rotor=mach, rpm=2000, excitation_hz=10, environment="vacuum", cache=cache)
    assert quiet(**base, voltage_rms=95, ac_bias=3).converged
    with pytest.raises(InputError, match="depol"):
        predict(**base, voltage_rms=120, ac_bias=3)
    assert quiet(**base, voltage_rms=60, ac_bias=3).converged


@pytest.mark.parametrize("kind", ["theodorsen", "loewy"])
def test_lift_deficiency_models_are_not_shared_between_drive_frequencies(froude, kind):
    # with analysis.blade_lift_deficiency the blade loads depend on the drive frequency: points
    # of one rotor speed through one cache must equal cold predictions (each assembled alone),
    # and an assembled model refuses another frequency
    rotor = froude.with_values(**{"analysis.blade_lift_deficiency": kind})
    cache = ModelCache()
    kw = dict(rpm=900, voltage_rms=95, collective_deg=6)
    warm = [quiet(rotor=rotor, harmonic=n, cache=cache, **kw) for n in (3, 4, 3)]
    cold = [quiet(rotor=rotor, harmonic=n, cache=ModelCache(), **kw) for n in (3, 4, 3)]
    for a, b in zip(warm, cold, strict=True):
        assert a.root_vertical_shear_amplitude_N == b.root_vertical_shear_amplitude_N
        assert a.flap_amplitude_deg == b.flap_amplitude_deg
    assert len(cache) == 2
    # the deficiency changes the blade loads (a lower |C|: another root shear than quasi-steady)
    paper = quiet(rotor=froude, harmonic=3, cache=ModelCache(), **kw)
    assert abs(warm[0].root_vertical_shear_amplitude_N
               - paper.root_vertical_shear_amplitude_N) > 0.05
    model = assemble(rotor, point(rotor, 900, harmonic=3, voltage_rms=95, collective_deg=6))
    assert model.blade_lift_point[0] == pytest.approx(2 * math.pi * 45.0)
    with pytest.raises(InputError, match="drive frequency"):
        model.with_drive(point(rotor, 900, harmonic=4, voltage_rms=95, collective_deg=6))


def test_a_coarse_mesh_warning_is_not_said_of_the_accepted_solution(mach):
    """The stability warning of the first (8-element) mesh escaped although the refined
    solution is stable (found by fuzzing; time marching agrees with the refined one, 3.479 deg).
    Only the accepted mesh's warnings are said; its verdict and the warning agree."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        p = predict(mach, rpm=3000, excitation_hz=10, voltage_rms=95, ac_bias=3)
    assert p.periodic_orbit_stable is True and p.converged is True
    assert not [w for w in caught if "unstable" in str(w.message)]


def test_answers_beyond_the_models_range_are_said_not_passed(froude, mach):
    """Found by fuzzing: a Froude resonance gave a flap of +-92 deg and a 30 deg collective a
    section lift coefficient of 2.3 (linear, no stall), both converged and stable.  References:
    the small-angle linkage delta = d tan(theta) (10 % off at 30 deg) and c_l,max = 1.0 of
    NACA 0012 at Re = 3.6e5 (Sheldahl & Klimas 1981); the section c_l is recomputed here from
    the trim's lift, q = rho (Omega r)^2 c / 2."""
    import warnings

    from smartrotor.physics.model import MAX_FLAP_DEG, MAX_SECTION_LIFT_COEFFICIENT

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        p = predict(froude, rpm=900, excitation_hz=88, voltage_rms=95, ac_bias=3)
    assert p.flap_half_peak_to_peak_deg > MAX_FLAP_DEG and p.within_model_range is False
    assert "small-angle" in p.model_range_note
    assert any("beyond the model's range" in str(w.message) for w in caught)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        stalled = predict(mach, rpm=2000, harmonic=4, voltage_rms=95, ac_bias=3,
                          collective_deg=30)
        ok = predict(mach, rpm=2000, harmonic=4, voltage_rms=95, ac_bias=3, collective_deg=6)
    assert stalled.within_model_range is False and "stall" in stalled.model_range_note
    assert ok.within_model_range is True and ok.model_range_note == ""
    # the section c_l by hand from the 6-deg trim: below the limit, and 2.3 at 30 deg
    from smartrotor.physics.condition import operating_point
    from smartrotor.physics.coupled import assemble
    from smartrotor.physics.model import hover_trim_and_rows

    for coll, low in ((6, True), (30, False)):
        cond, _ = operating_point(mach, 2000, harmonic=4, collective_deg=coll)
        model = assemble(mach, cond)
        trim, _ = hover_trim_and_rows(model)
        cl = trim.lift / (0.5 * 1.225 * (cond.omega * trim.radii) ** 2 * mach.rotor.chord)
        assert bool(cl.max() < MAX_SECTION_LIFT_COEFFICIENT) is low
