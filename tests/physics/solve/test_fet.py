"""Finite elements in time against exact harmonic solutions and a time-marching reference.

References: the exact steady-state harmonic response of linear systems,
``(K - w^2 M + i w C - G (i w - A)^-1 (Bq + i w Bv)) Q = F``, and scipy's Radau integration of the
same equations to a periodic steady state (physics-and-methods.md sec. 8).
"""

import dataclasses

import numpy as np
import pytest

from smartrotor.errors import InputError
from smartrotor.physics.hinge import CoulombFriction
from smartrotor.physics.solve.fet import (
    FetWorkspace,
    magnitude_sensitivity,
    solve_fet,
    solve_periodic,
)
from smartrotor.physics.solve.marching import solve_marching
from smartrotor.physics.solve.system import PeriodicSystem, SeparableForcing


def exact_harmonic(system, omega, force_amplitude):
    m = system.m
    dyn = system.K - omega**2 * system.M + 1j * omega * system.C
    if m:
        xq = np.linalg.solve(1j * omega * np.eye(m) - system.A, system.Bq + 1j * omega * system.Bv)
        dyn = dyn - system.G @ xq
    return np.linalg.solve(dyn, force_amplitude)


@pytest.mark.parametrize("harmonic", [1, 2, 3])
def test_single_dof_oscillator_exact(harmonic):
    # q'' + 2 zeta wn q' + wn^2 q = cos(k t), period 2 pi (physics-and-methods sec. 8)
    wn, zeta = 2.3, 0.05
    w = float(harmonic)
    system = PeriodicSystem(np.eye(1), np.array([[2 * zeta * wn]]), np.array([[wn**2]]),
                            lambda t: np.cos(w * t)[:, None], period=2 * np.pi)
    sol = solve_fet(system)
    exact = exact_harmonic(system, w, np.array([1.0]))
    t = np.linspace(0, 2 * np.pi, 400)
    q, _ = sol.evaluate(t)
    q_exact = np.real(exact[0] * np.exp(1j * w * t))
    # reference maximum errors for 8 elements of 5th order: 1.6e-7 (1/rev) ... 8e-5 (3/rev)
    limit = {1: 1.6e-7, 2: 8e-5, 3: 8e-5}[harmonic]
    assert np.max(np.abs(q[:, 0] - q_exact)) < limit
    assert abs(sol.harmonic("q", harmonic)[0] - exact[0]) / abs(exact[0]) < 1e-5


def random_linear_system(rng, n=4, m=3, period=0.05):
    a = rng.normal(size=(n, n))
    M = a @ a.T + n * np.eye(n)
    b = rng.normal(size=(n, n))
    K = 4e3 * (b @ b.T + n * np.eye(n))
    C = 0.1 * np.sqrt(4e3) * (M + K / 4e3)
    A = -np.diag(rng.uniform(50, 400, m))
    Bq = rng.normal(size=(m, n)) * 10
    Bv = rng.normal(size=(m, n))
    G = rng.normal(size=(n, m)) * 5
    f0 = rng.normal(size=n)
    omega = 2 * np.pi / period
    system = PeriodicSystem(M, C, K, lambda t: np.cos(omega * t)[:, None] * f0[None, :],
                            period, A=A, Bq=Bq, Bv=Bv, G=G)
    return system, omega, f0


def test_linear_system_with_states_matches_exact_harmonic_solution():
    system, omega, f0 = random_linear_system(np.random.default_rng(3))
    sol = solve_fet(system, n_elements=8, order=5)
    exact = exact_harmonic(system, omega, f0)
    fet = sol.harmonic("q", 1)
    assert np.max(np.abs(fet - exact)) / np.max(np.abs(exact)) < 1e-5
    assert sol.converged and sol.iterations == 0


def test_fet_converges_with_order():
    system, omega, f0 = random_linear_system(np.random.default_rng(5))
    exact = exact_harmonic(system, omega, f0)
    errors = [np.max(np.abs(solve_fet(system, n_elements=4, order=p).harmonic("q", 1) - exact))
              for p in (2, 3, 4, 5)]
    assert all(e2 < e1 for e1, e2 in zip(errors, errors[1:], strict=False))
    assert errors[-1] < 1e-3 * errors[0]


def friction_oscillator(magnitude, period=1.0 / 15):
    # single flap-like DOF: I d'' + c d' + k d = M0 cos(wt) - h sgn(d')
    omega = 2 * np.pi / period
    M = np.array([[1.0]])
    K = np.array([[(3 * omega) ** 2]])
    C = np.array([[2 * 0.2 * 3 * omega]])
    m0 = K[0, 0] * 0.15
    return PeriodicSystem(M, C, K, lambda t: m0 * np.cos(omega * t)[:, None], period,
                          friction=(CoulombFriction(np.array([1.0]), magnitude * m0),))


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.1, 0.4, 0.8])
def test_coulomb_friction_fet_matches_time_marching(ratio):
    # ratio 0.8: the flap sticks for part of the cycle; the time mesh must be refined
    system = friction_oscillator(ratio)
    fet = solve_periodic(system)
    assert fet.converged
    # the reference's own error: rtol 1e-8 moves its first harmonic by 1e-11 and its time history
    # by 1e-9 of the amplitude from rtol 1e-10 (ratios 0.1 and 0.8), 3x faster; far below 5e-3
    march = solve_marching(system, friction_eps=fet.friction_eps, rtol=1e-8, atol=1e-12)
    assert march.converged
    a_fet = abs(fet.harmonic("q", 1)[0])
    a_march = abs(march.harmonic("q", 1)[0])
    assert abs(a_fet - a_march) / a_march < 5e-3
    q_fet, _ = fet.evaluate(march.t)
    assert np.max(np.abs(q_fet[:, 0] - march.q[:, 0])) / a_march < 5e-3
    # friction reduces the response below the frictionless one
    linear = solve_fet(friction_oscillator(0.0))
    assert a_fet < abs(linear.harmonic("q", 1)[0])


@pytest.mark.slow
def test_linear_fet_matches_marching_with_states():
    system, omega, f0 = random_linear_system(np.random.default_rng(7), n=2, m=2)
    fet = solve_fet(system)
    march = solve_marching(system)
    h_fet, h_m = fet.harmonic("q", 1), march.harmonic("q", 1)
    assert np.max(np.abs(h_fet - h_m)) / np.max(np.abs(h_m)) < 1e-4


def test_circulant_solver_equals_sparse_lu():
    # the block-circulant Fourier solution is an exact rewrite of the global FET system
    import scipy.sparse.linalg as spla

    from smartrotor.physics.solve.fet import (
        CirculantSolver,
        TimeMesh,
        _linear_operator,
        _load_vector,
    )

    system, _, _ = random_linear_system(np.random.default_rng(11))
    for ne in (3, 4, 7, 8):
        mesh = TimeMesh(system.period, ne, 5, 10)
        b = _load_vector(system, mesh)
        y_ref = spla.splu(_linear_operator(system, mesh)).solve(b)
        y = CirculantSolver(system, mesh).solve(b)
        assert np.max(np.abs(y - y_ref)) < 1e-10 * np.max(np.abs(y_ref))


def test_unresolved_stick_slip_is_reported_not_returned_silently():
    # a strongly sticking oscillator on a mesh too coarse to be refined: converged is False and
    # a RuntimeWarning is raised (never a silent number)
    system = friction_oscillator(0.8)
    with pytest.warns(RuntimeWarning, match="not converged"):
        sol = solve_periodic(system, n_elements=4, order=2, max_elements=8)
    assert sol.converged is False


def test_marching_stops_on_an_unstable_system():
    # negative damping: no periodic steady state; the reference says so instead of returning
    system = PeriodicSystem(np.eye(1), np.array([[-0.5]]), np.array([[4.0]]),
                            lambda t: np.cos(t)[:, None], period=2 * np.pi)
    with pytest.warns(RuntimeWarning, match="diverges"):
        sol = solve_marching(system, max_periods=200)
    assert sol.converged is False and sol.periods < 200


def test_rate_influence_by_time_shift_equals_direct_product():
    # the friction influence matrix gathered from one element's responses (time invariance of a
    # uniform periodic mesh) is the direct product D J^-1 P, column for column
    from smartrotor.physics.solve.fet import (
        CirculantSolver,
        TimeMesh,
        _element_columns,
        _friction_operators,
        _gather_influence,
    )

    system, _, _ = random_linear_system(np.random.default_rng(5), n=3, m=2)
    system = dataclasses.replace(system, friction=(
        CoulombFriction(np.array([1.0, 0.0, 0.0]), 0.1),
        CoulombFriction(np.array([0.0, 1.0, -1.0]), 0.05)))
    for ne in (4, 8):
        mesh = TimeMesh(system.period, ne, 5, 10)        # the solver's quadrature
        fmesh = TimeMesh(system.period, ne, 5, 5)        # friction at `order` Gauss points
        lu = CirculantSolver(system, mesh)
        p_op, d_op = _friction_operators(system, fmesh)
        direct = np.asarray(d_op @ lu.solve(p_op.toarray()))
        cols = _element_columns(2, fmesh)            # what solve_fet solves for
        shifted = _gather_influence(np.asarray(d_op @ lu.solve(p_op[:, cols].toarray())), 2,
                                    fmesh)
        assert np.max(np.abs(shifted - direct)) < 1e-12 * np.max(np.abs(direct))


def test_joint_that_never_slips_is_solved_exactly():
    # friction larger than the drive: the mass is held for the whole cycle (closed form: no
    # motion); the locked solution needs no regularised iterations
    system = friction_oscillator(1.5)
    sol = solve_periodic(system)
    free = abs(solve_fet(friction_oscillator(0.0)).harmonic("q", 1)[0])
    assert sol.converged and sol.iterations == 0
    t = np.linspace(0, system.period, 200)
    qdot, _ = sol.evaluate(t, derivative=1)
    assert np.max(np.abs(qdot)) < 1e-8 * free
    assert np.max(np.abs(sol.friction_moment)) < system.friction[0].magnitude


def test_stable_friction_solution_is_not_switched():
    # det-sign test of the periodic solution (fet.switch_branch): a friction oscillator has a
    # unique, stable periodic solution, so the check leaves it alone
    sol = solve_periodic(friction_oscillator(0.4))
    assert sol.converged and sol.orbit_stable


def test_workspace_does_not_mix_systems_that_rub_on_different_coordinates():
    # review finding: two systems with the same period and mesh but friction on different
    # coordinates (the other term at zero magnitude) must not share friction operators
    system, _, _ = random_linear_system(np.random.default_rng(9), n=3, m=0)
    s1, s2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    a = dataclasses.replace(system, friction=(CoulombFriction(s1, 0.0),
                                              CoulombFriction(s2, 20.0)))
    b = dataclasses.replace(system, friction=(CoulombFriction(s1, 20.0),
                                              CoulombFriction(s2, 0.0)))
    workspace = FetWorkspace()
    solve_fet(a, workspace=workspace)
    shared = solve_fet(b, workspace=workspace)
    cold = solve_fet(b)
    np.testing.assert_allclose(shared.q, cold.q, rtol=0, atol=1e-9 * np.max(np.abs(cold.q)))


# ---- the friction solution does not depend on the path to it; its sensitivity to the magnitude


def scaled_friction(system, scale):
    return dataclasses.replace(system, friction=tuple(fr.with_magnitude(fr.magnitude * scale)
                                                      for fr in system.friction))


def test_width_is_the_fixed_point_of_the_sliding_rate():
    # reference: the rubbing rate of the solution itself, interpolated from its nodal values at
    # the friction unknowns' times (not the solver's internal rates)
    system = friction_oscillator(0.4)
    sol = solve_fet(system)
    rate, _ = sol.evaluate(sol.friction_times, derivative=1)
    assert sol.friction_eps[0] == pytest.approx(1e-3 * np.max(np.abs(rate[:, 0])), rel=1e-8)


@pytest.mark.parametrize("ratio", [0.4, 0.8])
def test_warm_started_solution_equals_cold_solution(ratio):
    # a workspace keeps the factorised operators and the last friction solution of each mesh
    # (reused for exactly the same equations only); after other magnitudes were solved on it
    # the result must be the cold solve's, to round-off
    system = friction_oscillator(ratio)
    workspace = FetWorkspace()
    for neighbour in (1.1, 0.9, 1.0):           # previous points of a sweep, then this one
        solve_periodic(scaled_friction(system, neighbour), workspace=workspace)
    warm = solve_periodic(system, workspace=workspace)
    cold = solve_periodic(system)
    assert warm.mesh == cold.mesh and warm.converged and cold.converged
    scale = np.max(np.abs(cold.q))
    assert np.max(np.abs(warm.q - cold.q)) < 1e-10 * scale
    assert warm.friction_eps[0] == pytest.approx(cold.friction_eps[0], rel=1e-9)


@pytest.mark.parametrize("ratio, tol", [(0.4, 1e-6), (0.8, 5e-5)])
def test_magnitude_sensitivity_matches_central_difference(ratio, tol):
    # reference: central difference of two cold solves with the friction magnitude scaled by
    # 1 +- delta.  ratio 0.8: the mass sticks for part of each cycle.  The width of the
    # regularised law moves with the magnitude (its fixed point); holding it fixed would be off
    # by 1e-4 (0.4) to 2e-3 (0.8) -- larger than these tolerances
    system = friction_oscillator(ratio)
    workspace = FetWorkspace()
    sol = solve_periodic(system, workspace=workspace)
    derivative = magnitude_sensitivity(system, sol, workspace)[0]

    def central(delta):
        up = solve_periodic(scaled_friction(system, 1 + delta))
        down = solve_periodic(scaled_friction(system, 1 - delta))
        assert up.mesh == down.mesh == sol.mesh
        return (up.harmonic("q", 1)[0] - down.harmonic("q", 1)[0]) / (2 * delta)

    coarse, fine = (abs(central(d) - derivative) / abs(derivative) for d in (1e-3, 1e-4))
    assert fine < tol
    assert fine < coarse / 20                      # the difference converges to it (O(delta^2))
    # friction reduces the response: more friction, smaller amplitude
    c1 = sol.harmonic("q", 1)[0]
    assert np.real(np.conj(c1) * derivative) < 0
    # without a workspace the operators are rebuilt: the same derivative
    assert magnitude_sensitivity(system, sol)[0] == pytest.approx(derivative, rel=1e-9)


def test_magnitude_sensitivity_of_a_joint_that_never_slips_is_zero():
    # reference: the locked solution holds the mass still whatever the (larger) magnitude, so
    # the cold solves at +-1 % agree
    system = friction_oscillator(1.5)
    sol = solve_periodic(system)
    assert sol.stuck
    assert np.all(magnitude_sensitivity(system, sol) == 0)
    up = solve_periodic(scaled_friction(system, 1.01)).harmonic("q", 1)[0]
    down = solve_periodic(scaled_friction(system, 0.99)).harmonic("q", 1)[0]
    assert abs(up - down) < 1e-9 * abs(solve_fet(friction_oscillator(0.0)).harmonic("q", 1)[0])


def test_magnitude_sensitivity_rejects_a_foreign_solution():
    sol = solve_periodic(friction_oscillator(0.4))
    two = dataclasses.replace(friction_oscillator(0.4), friction=(
        CoulombFriction(np.array([1.0]), 1.0), CoulombFriction(np.array([1.0]), 2.0)))
    with pytest.raises(InputError, match="do not fit"):
        magnitude_sensitivity(two, sol)


def test_circulant_solver_keeps_element_nodes_near_element_resonance():
    # an element whose damped natural period is twice its length: its two-point problem with
    # both ends held is singular, so the interior nodes cannot be eliminated; the solver keeps
    # them (reference: the sparse LU of the global system)
    import scipy.sparse.linalg as spla

    from smartrotor.physics.solve.fet import (
        CirculantSolver,
        TimeMesh,
        _element_time_matrices,
        _linear_operator,
        _load_vector,
    )

    period, ne = 1.0, 8
    st, _, mt = _element_time_matrices(5, 10)
    inner = slice(1, 5)
    lam = np.min(np.real(np.linalg.eigvals(np.linalg.solve(mt[inner, inner], st[inner, inner]))))
    wn = np.sqrt(lam) * ne / period                  # discrete resonance of one element
    for zeta, condensed in ((1e-6, False), (0.05, True)):
        system = PeriodicSystem(np.eye(1), np.array([[2 * zeta * wn]]), np.array([[wn**2]]),
                                lambda t: np.cos(2 * np.pi * t / period)[:, None], period)
        mesh = TimeMesh(period, ne, 5, 10)
        solver = CirculantSolver(system, mesh)
        b = _load_vector(system, mesh)
        ref = spla.splu(_linear_operator(system, mesh)).solve(b)
        assert solver.condensed is condensed
        assert np.max(np.abs(solver.solve(b) - ref)) < 1e-8 * np.max(np.abs(ref))


@dataclasses.dataclass(frozen=True)
class DirectLawOnly:
    """A Coulomb term without the inverse law: the finer meshes are reached by continuation."""

    term: CoulombFriction

    @property
    def selector(self):
        return self.term.selector

    @property
    def magnitude(self):
        return self.term.magnitude

    def sign(self, rate, width):
        return self.term.sign(rate, width)

    def sign_slope(self, rate, width):
        return self.term.sign_slope(rate, width)

    def with_magnitude(self, magnitude):
        return DirectLawOnly(self.term.with_magnitude(magnitude))


@pytest.mark.parametrize("ratio", [0.4, 0.8])
def test_inverse_law_start_of_a_finer_mesh_reaches_the_continuations_solution(ratio):
    # reference: the same regularised equations on the finer mesh solved by the continuation
    # from three times the width (the path of a term without `rate_of_sign`); the step in the
    # inverse form where the coarse joint holds (and the continuation's stages started the same
    # way) must reach the same solution, to round-off.  (Ratio 0.8 on 16 elements is a case
    # where the Newton iterations after that step fail and the continuation takes over.)
    system = friction_oscillator(ratio)
    direct = dataclasses.replace(system, friction=tuple(DirectLawOnly(fr)
                                                        for fr in system.friction))
    coarse = solve_fet(system, n_elements=8)
    held = np.abs(coarse.friction_moment[0]) < 0.999 * system.friction[0].magnitude
    assert coarse.converged and held.any() and not held.all()   # holds part of the cycle
    for n_elements in (16, 32):
        predicted = solve_fet(system, n_elements=n_elements, warm_start=coarse)
        continued = solve_fet(direct, n_elements=n_elements, warm_start=coarse)
        assert predicted.converged and continued.converged
        scale = np.max(np.abs(continued.q))
        assert np.max(np.abs(predicted.q - continued.q)) < 1e-10 * scale


def test_separable_forcing_gives_the_load_vector_of_its_values():
    # reference: the same forcing as a plain function of time (the quadrature of f(t) itself);
    # signals times fixed loads are integrated per signal instead (the element integrals of S(t))
    system, omega, f0 = random_linear_system(np.random.default_rng(7))
    f1 = np.random.default_rng(8).normal(size=f0.size)

    def signals(t):
        return np.column_stack([np.cos(omega * t), np.sin(2 * omega * t) ** 2])

    loads = np.vstack([f0, f1])
    separable = dataclasses.replace(system, forcing=SeparableForcing(signals, loads))
    plain = dataclasses.replace(system, forcing=lambda t: signals(t) @ loads)
    t = np.linspace(0.0, system.period, 7)
    assert np.array_equal(separable.force(t), plain.force(t))
    a, b = solve_fet(separable), solve_fet(plain)
    assert np.max(np.abs(a.q - b.q)) < 1e-12 * np.max(np.abs(b.q))
    assert np.max(np.abs(a.x - b.x)) < 1e-12 * np.max(np.abs(b.x))


def keyed_oscillator(amplitude, key_amplitude=None, load=1.0, magnitude=0.4):
    # the friction oscillator driven through a SeparableForcing whose key names its amplitude
    base = friction_oscillator(magnitude)
    omega = 2 * np.pi / base.period
    m0 = base.K[0, 0] * 0.15

    def signals(t):
        return amplitude * np.cos(omega * t)[:, None]

    key = ("cosine", amplitude if key_amplitude is None else key_amplitude)
    return dataclasses.replace(base, forcing=SeparableForcing(signals, np.array([[m0 * load]]),
                                                              key))


def test_load_vector_is_reused_only_for_an_equal_forcing_key():
    # reference: each system solved in a fresh workspace (nothing reused).  In one shared
    # workspace, drives A, B, A, then A with other loads: every solution equals its fresh solve,
    # i.e. a load vector is never taken for another drive or other loads.
    workspace = FetWorkspace()
    systems = [keyed_oscillator(1.0), keyed_oscillator(0.7), keyed_oscillator(1.0),
               keyed_oscillator(1.0, load=1.3)]
    for system in systems:
        shared = solve_periodic(system, workspace=workspace)
        fresh = solve_periodic(system, workspace=FetWorkspace())
        assert shared.mesh.n_elements == fresh.mesh.n_elements
        assert np.max(np.abs(shared.q - fresh.q)) < 1e-12 * np.max(np.abs(fresh.q))
    # the key is what is trusted: a forcing with another amplitude but A's key is given A's
    # load (this is why keys must name every property of the signals)
    solve_periodic(keyed_oscillator(1.0), workspace=workspace)
    liar = solve_periodic(keyed_oscillator(0.7, key_amplitude=1.0), workspace=workspace)
    honest = solve_periodic(keyed_oscillator(1.0), workspace=FetWorkspace())
    assert np.max(np.abs(liar.q - honest.q)) < 1e-12 * np.max(np.abs(honest.q))


def test_a_drive_of_another_amplitude_shares_the_unit_load_and_equals_its_cold_solve():
    # reference: fresh solves (nothing reused).  A keyed forcing carries its amplitude apart
    # from its shape: drives of one shape at several amplitudes reuse the unit load vector and
    # response on a shared operator, and the result is the same arithmetic as a cold solve --
    # bit for bit, whatever was solved before (a voltage sweep is path-independent)
    base = friction_oscillator(0.4)
    omega = 2 * np.pi / base.period
    m0 = base.K[0, 0] * 0.15

    def drive(amplitude):
        return dataclasses.replace(base, forcing=SeparableForcing(
            lambda t: np.cos(omega * t)[:, None], np.array([[m0]]), ("cosine",), amplitude))

    workspace = FetWorkspace()
    for amplitude in (1.0, 0.55, 2.0, 1.0, 0.3):
        shared = solve_periodic(drive(amplitude), workspace=workspace)
        fresh = solve_periodic(drive(amplitude), workspace=FetWorkspace())
        assert shared.mesh.n_elements == fresh.mesh.n_elements
        assert np.array_equal(shared.q, fresh.q) and np.array_equal(shared.x, fresh.x)
    # and it is the forcing amplitude * S(t) @ loads, solved as a plain function of time
    plain = dataclasses.replace(base, forcing=lambda t: 0.55 * m0 * np.cos(omega * t)[:, None])
    a = solve_periodic(drive(0.55), workspace=workspace)
    b = solve_periodic(plain)
    assert np.max(np.abs(a.q - b.q)) < 1e-9 * np.max(np.abs(b.q))


def test_forcing_without_key_is_integrated_every_time():
    # reference: a SeparableForcing without a key has no identity; two different drives in
    # one workspace give their own (fresh) solutions
    workspace = FetWorkspace()
    for amplitude in (1.0, 0.7):
        system = keyed_oscillator(amplitude)
        system = dataclasses.replace(system, forcing=dataclasses.replace(system.forcing,
                                                                          signals_key=None))
        shared = solve_periodic(system, workspace=workspace)
        fresh = solve_periodic(system, workspace=FetWorkspace())
        assert np.max(np.abs(shared.q - fresh.q)) < 1e-12 * np.max(np.abs(fresh.q))


def test_load_vector_kept_is_that_of_the_last_system_solved_on_the_operator():
    # reference: fresh solves.  The friction sensitivity of another drive (B) solves B's load on
    # the same operators in between; the next solve of A must not take B's load for A's
    workspace = FetWorkspace()
    a, b = keyed_oscillator(1.0), keyed_oscillator(0.7)
    solve_periodic(a, workspace=workspace)
    sol_b = solve_periodic(b, workspace=workspace)
    solve_periodic(a, workspace=workspace)
    magnitude_sensitivity(b, sol_b, workspace)
    again = solve_periodic(a, workspace=workspace)
    fresh = solve_periodic(a, workspace=FetWorkspace())
    assert np.max(np.abs(again.q - fresh.q)) < 1e-12 * np.max(np.abs(fresh.q))


def test_friction_operators_written_directly_equal_the_coordinate_construction():
    # the compressed P and D written directly (sorted rows, the last element's wrap to node 0
    # first) are the matrices scipy's conversion from coordinates gives, entry for entry and in
    # the same stored order (so every product with them sums in the same order)
    from smartrotor.physics.solve.fet import (
        TimeMesh,
        _friction_operators,
        _friction_operators_coo,
    )

    system, _, _ = random_linear_system(np.random.default_rng(7), n=4, m=2)
    one = (CoulombFriction(np.array([0.0, 1.0, -0.5, 0.0]), 0.1),)
    two = one + (CoulombFriction(np.array([2.0, 0.0, 0.0, 1.0]), 0.05),)
    for terms in (one, two):
        sys_k = dataclasses.replace(system, friction=terms)
        for ne in (1, 2, 3, 8, 16):
            fmesh = TimeMesh(system.period, ne, 5, 5)
            for direct, coo in zip(_friction_operators(sys_k, fmesh),
                                   _friction_operators_coo(sys_k, fmesh), strict=True):
                coo.sort_indices()
                assert direct.shape == coo.shape and direct.format == coo.format
                assert np.array_equal(direct.indptr, coo.indptr)
                assert np.array_equal(direct.indices, coo.indices)
                assert np.array_equal(direct.data, coo.data)


def test_influence_from_element_zero_columns_matches_a_loop_over_the_shifts():
    # H[e, e'] = C[(e - e') mod ne] built by explicit loops over the element pairs: the
    # strided gather, its row maxima and the locked-joint factors from the element-0 columns
    # alone (row sums over all shifts) agree with the dense H
    from smartrotor.physics.solve.fet import TimeMesh, _gather_influence, _influence_row_size
    from smartrotor.physics.solve.friction import locked_factors, locked_factors_circulant

    rng = np.random.default_rng(11)
    for n_terms, ne, ng in ((1, 6, 5), (2, 4, 3), (1, 32, 5)):
        mesh = TimeMesh(1.0, ne, 5, ng)
        w = n_terms * ng
        h0 = rng.standard_normal((n_terms * ne * ng, w))
        blocks = h0.reshape(n_terms, ne, ng, n_terms, ng)
        loop = np.empty((n_terms, ne, ng, n_terms, ne, ng))
        for e in range(ne):
            for f in range(ne):
                loop[:, e, :, :, f, :] = blocks[:, (e - f) % ne]
        loop = loop.reshape(n_terms * ne * ng, -1)
        h = _gather_influence(h0, n_terms, mesh)
        assert np.array_equal(h, loop)
        assert np.array_equal(_influence_row_size(h0, n_terms, mesh),
                              np.max(np.abs(loop), axis=1))
        dense = locked_factors(loop, n_terms, ne, ng)
        circulant = locked_factors_circulant(h0, n_terms, ne, ng)
        assert np.array_equal(dense[0], circulant[0]) and np.array_equal(dense[1], circulant[1])
        assert np.allclose(dense[2], circulant[2], rtol=1e-13, atol=0)
