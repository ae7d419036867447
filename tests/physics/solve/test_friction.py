"""The friction equations at the Gauss points (smartrotor.physics.solve.friction).

References: the scalar equation ``phi = h tanh((v - k phi) / eps)`` solved by bisection
(scipy.optimize.brentq); scipy.optimize.root (MINPACK's hybrid method) on the same equations
with a positive definite influence matrix, for which the solution is unique (docs/solver.md,
"When the solution is provably unique"); the exact Coulomb solution of a joint held still
(``H phi = v_lin`` with ``|phi| < h``); and the solver's own strict continuation.
"""

import numpy as np
import pytest
from scipy.optimize import brentq, root

from smartrotor.physics.hinge import CoulombFriction
from smartrotor.physics.solve.friction import (
    FrictionLaw,
    locked_factors,
    locked_moments,
    newton_friction,
    solve_friction,
    solve_friction_from,
)


def law_of(magnitudes, n_points):
    terms = tuple(CoulombFriction(np.eye(len(magnitudes))[i], float(h))
                  for i, h in enumerate(magnitudes))
    return FrictionLaw(terms, n_points)


@pytest.mark.parametrize("v_lin", [0.3, 0.9, 1.1, 5.0, -2.0])
def test_newton_scalar_against_bisection(v_lin):
    # one Gauss point, H = k: phi = h tanh((v_lin - k phi) / eps) has one root (the right-hand
    # side decreases in phi); holding for |v_lin| < k h, sliding beyond
    k, h, eps = 2.0, 0.5, 1e-3
    law = law_of([h], 1)
    hmat = np.array([[k]])
    phi, converged, _, res, sign = newton_friction(np.array([v_lin]), hmat, law, np.zeros(1),
                                                   eps, 1e-10, 60)
    exact = brentq(lambda p: p - h * np.tanh((v_lin - k * p) / eps), -h, h, xtol=1e-15)
    assert converged and res < 1e-10
    assert phi[0] == pytest.approx(exact, abs=1e-12)
    assert sign == 1                      # 1 + h k sech^2 / eps > 0
    if abs(v_lin) < k * h:
        # held: the rate is the law's inverse at the moment held, a few widths at most
        rate = v_lin - k * phi[0]
        assert rate == pytest.approx(eps * np.arctanh(phi[0] / h), rel=1e-8)
        assert abs(rate) < 5 * eps
    else:
        assert phi[0] == pytest.approx(np.sign(v_lin) * h, rel=1e-6)


def test_solve_friction_unique_solution_against_minpack():
    # H symmetric positive definite: g(phi) = phi - h tanh((v - H phi)/eps) has one root for
    # any eps; the continuation's root at its fixed-point width must be MINPACK's at that width
    rng = np.random.default_rng(3)
    n = 24
    a = rng.standard_normal((n, n))
    hmat = a @ a.T / n + 0.5 * np.eye(n)
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    v_lin = 1.5 * np.sin(t) + 0.4 * np.sin(3 * t)
    law = law_of([0.6], n)
    phi, eps, converged, _, res, sign = solve_friction(v_lin, hmat, law, 1e-3, 1e-10)
    assert converged and sign == 1
    v = v_lin - hmat @ phi
    assert eps == pytest.approx(1e-3 * np.max(np.abs(v)), rel=1e-8)     # the fixed point
    # MINPACK from moments 3 % of the limit away (from zero it stalls on the steep law): the
    # root is unique (the certificate below), so any root it finds must be this one
    assert np.linalg.eigvalsh(eps / 0.6 * np.eye(n) + 0.5 * (hmat + hmat.T)).min() > 0
    start = phi + 0.03 * 0.6 * np.random.default_rng(1).standard_normal(n)
    ref = root(lambda p: p - 0.6 * np.tanh((v_lin - hmat @ p) / eps), start,
               method="hybr", options=dict(xtol=1e-14, maxfev=200000))
    assert np.max(np.abs(ref.x - 0.6 * np.tanh((v_lin - hmat @ ref.x) / eps))) < 1e-10
    assert np.max(np.abs(phi - ref.x)) < 1e-10
    # the residual itself, independently of MINPACK
    assert np.max(np.abs(phi - 0.6 * np.tanh(v / eps))) / 0.6 < 1e-10


def test_locked_moments_hold_a_joint_that_friction_can_hold():
    # a block-circulant H (one term, 6 elements x 3 Gauss points) built from a smooth kernel:
    # rates from moments within the Coulomb limit are held exactly (H phi = v_lin); rates
    # beyond sum_j |H_ij| h cannot be held (None)
    ne, ng = 6, 3
    tg = (np.arange(ne)[:, None] + np.array([0.2, 0.5, 0.8])[None, :]).ravel() / ne
    dt = tg[:, None] - tg[None, :]
    hmat = (np.sin(2 * np.pi * dt) + 0.3 * np.sin(4 * np.pi * dt + 0.4)
            + 0.1 * np.cos(2 * np.pi * dt))
    magnitude = np.full(ne * ng, 1.0)
    phi_true = 0.5 * np.cos(2 * np.pi * tg) + 0.2 * np.sin(4 * np.pi * tg)
    v_lin = hmat @ phi_true
    factors = locked_factors(hmat, 1, ne, ng)
    phi = locked_moments(v_lin, hmat, magnitude, 1, ne, ng, factors)
    assert phi is not None
    assert np.max(np.abs(hmat @ phi - v_lin)) < 1e-10
    assert np.all(np.abs(phi) < 1.0)
    assert locked_moments(40 * v_lin, hmat, magnitude, 1, ne, ng, factors) is None


@pytest.mark.parametrize("max_iter", [2, 3, 4, 6])
def test_continuation_reports_what_its_last_stage_reached(max_iter):
    # regression (review of the loose stage tolerance): stages on the way are solved to 1e-2
    # only; a last stage that then cannot reach tol (here: too few Newton iterations allowed)
    # must not be returned as converged.  Reference: the residual of the moments returned
    # (``converged`` <=> residual < tol) and the tolerance-1e-8 continuation of every stage.
    from smartrotor.config import load_rotor
    from smartrotor.physics.condition import operating_point
    from smartrotor.physics.model import ModelCache
    from smartrotor.physics.solve import fet

    rotor = load_rotor("froude")
    condition, overrides = operating_point(rotor, rpm=900, harmonic=1, voltage_rms=20, mu=0.3)
    system = fet._active_system(ModelCache().model(rotor, overrides, condition).system)
    op = fet._operator(system, fet.TimeMesh(system.period, 8, 5, 10), None)
    y_lin = fet._linear_response(system, op)        # builds the friction operator
    fop = op.friction
    v_lin = fop.rates(y_lin)
    law = FrictionLaw(system.friction, fop.mesh.n_elements * fop.mesh.n_gauss)
    phi, eps, converged, _, res, _ = solve_friction(v_lin, fop.influence, law, 1e-3, 1e-8,
                                                    max_iter, None, fop.row_size)
    _, _, true_res = law.residual(v_lin, fop.influence, phi, eps)
    assert converged == (true_res < 1e-8)
    assert res == pytest.approx(true_res, rel=1e-6, abs=1e-14)
    strict = solve_friction_from(v_lin, fop.influence, law, 1e-3, 1e-8, max_iter,
                                 np.zeros_like(v_lin), None, row_size=fop.row_size,
                                 stage_tol=1e-8)
    if strict[2]:
        assert converged
