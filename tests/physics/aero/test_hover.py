"""Tests of hover aerodynamics (smartrotor.physics.aero.hover).

References: ideal-twist momentum theory (uniform inflow, Leishman 2006 sec. 3.3.5), the annulus
momentum balance with Prandtl tip loss (Leishman eqs. 3.118-3.131), the BEMT closed form for an
untwisted blade integrated independently with scipy.integrate.quad, the closed-form twist of a
uniform blade under the propeller moment, polynomial energy integrals of the quasi-steady loads,
and the paper's calibration item C3 (6 lb thrust per blade, Koratkar & Chopra 2000 sec. IV).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.polynomial import polynomial as P
from scipy.integrate import quad

from smartrotor.config import load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.aero.hover import (
    HoverAero,
    aero_matrices,
    bemt_inflow,
    hover_trim,
    lift_slope,
    prandtl_tip_loss,
    steady_hover,
    uniform_inflow_hover,
)
from smartrotor.physics.environment import Atmosphere, sea_level
from smartrotor.physics.structure.blade import assemble_blade, uniform_sections

FROUDE_OMEGA = 900 * 2 * math.pi / 60
C3_THRUST_N = 26.68        # 6 lb per blade at 900 rpm, 6 deg collective (paper sec. IV; C3)


def test_ideal_twist_gives_uniform_inflow_of_momentum_theory():
    sigma, a, theta_tip = 0.06, 5.7, math.radians(8)
    r = np.linspace(0.1, 1.0, 37)
    lam = bemt_inflow(r, theta_tip / r, sigma, a, 2, tip_loss=False)
    # C_T = sigma a /4 (theta_tip - lambda), lambda = sqrt(C_T/2)  ->  quadratic in lambda
    k = sigma * a / 4
    lam_ref = (-k + math.sqrt(k * k + 8 * k * theta_tip)) / 4
    np.testing.assert_allclose(lam, lam_ref, rtol=1e-12)


def test_bemt_with_tip_loss_satisfies_the_annulus_momentum_balance():
    sigma, a, n_b, theta = 0.053, 5.73, 2, math.radians(6)
    r = np.linspace(0.2, 0.999, 50)
    lam = bemt_inflow(r, np.full_like(r, theta), sigma, a, n_b, tip_loss=True)
    f = prandtl_tip_loss(r, lam, n_b)
    blade_element = 0.5 * sigma * a * (theta * r**2 - lam * r)     # dC_T/dr
    momentum = 4 * f * lam**2 * r
    np.testing.assert_allclose(blade_element, momentum, rtol=1e-8, atol=1e-12)
    assert np.all(np.diff(f) <= 0) and f[0] == pytest.approx(1.0, abs=1e-6)


def test_uniform_inflow_closed_form_satisfies_both_relations():
    sigma, a, theta = 0.053, 5.73, math.radians(6)
    ct, lam = uniform_inflow_hover(theta, sigma, a)
    assert ct / sigma == pytest.approx(a / 6 * (theta - 1.5 * lam), rel=1e-12)
    assert lam == pytest.approx(math.sqrt(ct / 2), rel=1e-12)


def _stiff_uniform_blade(omega, length=0.9, cutout=0.15):
    sections = uniform_sections(length, 12, 0.3, 1e6, 1e6, 1e-4)
    aero = HoverAero(radius=length, n_blades=2, chord=0.07, lift_slope=5.7, root_cutout=cutout)
    return assemble_blade(sections, omega), aero


def test_rigid_blade_thrust_matches_integrated_bemt_closed_form():
    omega, theta, rho = 80.0, math.radians(7), 1.225
    model, aero = _stiff_uniform_blade(omega)
    trim = steady_hover(model, aero, theta, tip_loss=False)
    sa = aero.solidity * aero.lift_slope
    big_r = aero.radius

    def dthrust(x):
        r = x / big_r
        lam = sa / 16 * (math.sqrt(1 + 32 * theta * r / sa) - 1)     # Leishman eq. 3.71
        return 0.5 * rho * aero.chord * aero.lift_slope * (omega * x) ** 2 * (theta - lam / r)

    ref, _ = quad(dthrust, aero.root_cutout, big_r)
    assert trim.thrust_per_blade == pytest.approx(ref, rel=1e-6)
    assert trim.converged


def test_propeller_moment_twist_matches_closed_form():
    """Uniform blade, no air: GJ phi'' - k phi = k sin(th)cos(th), phi(0) = 0, phi'(L) = 0."""
    omega, theta, gj, m, km1, km2, length = 150.0, math.radians(10), 2.0, 0.3, 0.002, 0.015, 0.8
    sections = uniform_sections(length, 20, m, 30.0, gj, m * (km1**2 + km2**2), km1, km2)
    model = assemble_blade(sections, omega)
    aero = HoverAero(radius=length, n_blades=2, chord=0.07, lift_slope=5.7, root_cutout=0.1)
    trim = steady_hover(model, aero, theta, atmosphere=Atmosphere("none", 1e-15, 340.0))
    k = omega**2 * m * (km2**2 - km1**2)
    mu = math.sqrt(k / gj)
    ref = -math.sin(theta) * math.cos(theta) * (1 - 1 / math.cosh(mu * length))
    assert trim.tip_twist == pytest.approx(ref, rel=1e-4)


def _field(model, w_poly, phi_poly):
    full = np.zeros(model.n_global)
    for i, x in enumerate(model.nodes):
        full[4 * i] = P.polyval(x, w_poly)
        full[4 * i + 1] = P.polyval(x, P.polyder(w_poly))
        full[4 * i + 2] = P.polyval(x, phi_poly)
    full[3::4] = P.polyval(0.5 * (model.nodes[:-1] + model.nodes[1:]), phi_poly)
    return full[model.free]


def test_aero_matrices_match_the_virtual_work_of_quasi_steady_loads():
    omega, rho = 100.0, 1.225
    sections = uniform_sections(0.8, 7, 0.3, 20.0, 3.0, 8e-5)
    model = assemble_blade(sections, omega)
    c, a, xa, xea, cut = 0.076, 5.7, 0.004, 0.015, 0.17
    aero = HoverAero(radius=0.8, n_blades=2, chord=c, lift_slope=a, root_cutout=cut,
                     ac_aft_of_elastic_axis=xa, elastic_axis_from_leading_edge=xea)
    mats = aero_matrices(model, aero, sea_level())
    w, phi = np.array([0.0, 0.0, 1.0, 0.5]), np.array([0.0, 1.0, -0.4])
    u = _field(model, w, phi)
    q, d34, b = 0.5 * rho * c * a, 0.75 * c - xea, c / 2
    x = np.array([0.0, 1.0])
    big_u = omega * x

    def integral(poly):
        anti = P.polyint(poly)
        return P.polyval(0.8, anti) - P.polyval(cut, anti)

    gen = P.polysub(w, xa * np.asarray(phi))       # virtual displacement of the lift at the a.c.
    # -u^T A_K u = int q U^2 phi (w - x_A phi)
    work_k = integral(q * P.polymul(P.polypow(big_u, 2), P.polymul(phi, gen)))
    assert -u @ mats.A_K @ u == pytest.approx(work_k, rel=1e-10)
    # -u^T A_C u = int q U (-w + d34 phi)(w - x_A phi) - pi rho b^3 U phi^2   (u' = u)
    alpha_rate = P.polyadd(-np.asarray(w), d34 * np.asarray(phi))
    work_c = integral(P.polysub(q * P.polymul(big_u, P.polymul(alpha_rate, gen)),
                                math.pi * rho * b**3 * P.polymul(big_u, P.polypow(phi, 2))))
    assert -u @ mats.A_C @ u == pytest.approx(work_c, rel=1e-10)


def test_prandtl_glauert_option_scales_lift_slope():
    rotor = load_rotor("mach")
    from smartrotor.physics.aero.hover import hover_aero
    aero = hover_aero(rotor)
    x = np.array([0.3, 0.9])
    omega = rotor.rotor.operating_speed
    inc = lift_slope(aero, omega, x, sea_level(), compressible=False)
    com = lift_slope(aero, omega, x, sea_level(), compressible=True)
    mach = omega * x / 340.3
    np.testing.assert_allclose(com / inc, 1 / np.sqrt(1 - mach**2))
    np.testing.assert_allclose(inc, rotor.airfoil.lift_slope)


def test_froude_steady_thrust_per_blade_c3():
    trim = hover_trim(load_rotor("froude"), FROUDE_OMEGA, math.radians(6))
    assert trim.thrust_per_blade == pytest.approx(C3_THRUST_N, rel=0.10)
    assert trim.converged
    assert trim.tip_flap_deflection > 0          # thrust bends the blade up


def test_bad_input_is_rejected():
    rotor = load_rotor("froude")
    with pytest.raises(InputError, match="collective"):
        hover_trim(rotor, FROUDE_OMEGA, math.radians(31))
    with pytest.raises(InputError, match="rotor speed"):
        hover_trim(rotor, -5.0, 0.1)
    with pytest.raises(InputError, match="rotor speed"):
        hover_trim(rotor, 0.0, 0.1)


def test_apparent_mass_matrices_match_theodorsen_noncirculatory_loads():
    # Theodorsen's noncirculatory lift pi rho b^2 (h'' + U alpha' - b a alpha'') at the elastic
    # axis and moment pi rho b^2 (b a h'' - b^2 (1/8 + a^2) alpha'') (NACA 496), with h = -w,
    # alpha = phi; their virtual work on polynomial fields integrated exactly (numpy polynomials)
    omega, rho = 100.0, 1.225
    sections = uniform_sections(0.8, 7, 0.3, 20.0, 3.0, 8e-5)
    model = assemble_blade(sections, omega)
    c, a, xa, xea, cut = 0.076, 5.7, 0.004, 0.015, 0.17
    aero = HoverAero(radius=0.8, n_blades=2, chord=c, lift_slope=a, root_cutout=cut,
                     ac_aft_of_elastic_axis=xa, elastic_axis_from_leading_edge=xea,
                     apparent_mass=True)
    plain = aero_matrices(model, aero, sea_level(), apparent_mass=False)
    mats = aero_matrices(model, aero, sea_level())
    w, phi = np.array([0.0, 0.0, 1.0, 0.5]), np.array([0.0, 1.0, -0.4])
    u = _field(model, w, phi)
    b = c / 2
    ea = (xea - b) / b
    k = math.pi * rho * b * b
    big_u = omega * np.array([0.0, 1.0])

    def integral(poly):
        anti = P.polyint(poly)
        return P.polyval(0.8, anti) - P.polyval(cut, anti)

    # u'' = u: -u^T A_M u = int L_nc w + M_nc phi with the accelerations equal to the field
    l_acc = k * P.polysub(-np.asarray(w), b * ea * np.asarray(phi))
    m_acc = k * P.polysub(-b * ea * np.asarray(w), b * b * (0.125 + ea * ea) * np.asarray(phi))
    work_m = integral(P.polyadd(P.polymul(l_acc, w), P.polymul(m_acc, phi)))
    assert -u @ mats.A_M @ u == pytest.approx(work_m, rel=1e-10)
    # u' = u: the noncirculatory lift pi rho b^2 U phi' adds to the damping, at the elastic axis
    work_c = integral(k * P.polymul(big_u, P.polymul(phi, w)))
    assert -u @ (mats.A_C - plain.A_C) @ u == pytest.approx(work_c, rel=1e-10)
    assert np.array_equal(mats.A_K, plain.A_K)
    assert not np.any(plain.A_M)


def test_configuration_switches_reach_the_blade_aerodynamics():
    # analysis.blade_compressibility / blade_apparent_mass of the rotor file (issue 14 switches)
    from smartrotor.physics.aero.hover import hover_aero
    rotor = load_rotor("mach")
    assert rotor.analysis.blade_compressibility and rotor.analysis.blade_apparent_mass
    on = hover_aero(rotor)
    off = hover_aero(rotor.with_values(**{"analysis.blade_compressibility": False,
                                          "analysis.blade_apparent_mass": False}))
    x = np.array([0.5, 0.9])
    omega = rotor.rotor.operating_speed
    mach = omega * x / sea_level().speed_of_sound
    np.testing.assert_allclose(lift_slope(on, omega, x, sea_level())
                               / lift_slope(off, omega, x, sea_level()), 1 / np.sqrt(1 - mach**2))
    t_on = hover_trim(rotor, omega, math.radians(6))
    t_off = hover_trim(rotor.with_values(**{"analysis.blade_compressibility": False}), omega,
                       math.radians(6))
    assert t_on.thrust_per_blade > 1.03 * t_off.thrust_per_blade


@pytest.mark.parametrize("kind", ["theodorsen", "loewy"])
def test_lift_deficiency_rows_give_c_of_k_times_the_circulatory_lift_at_the_drive(kind):
    # the frequency-matched equivalent F l + (G/omega) l' of C = F + iG (Theodorsen, NACA 496;
    # Loewy 1957): for a harmonic motion at the drive frequency the section lift is exactly
    # C(k(r)) times the quasi-steady circulatory lift plus the (unlagged) noncirculatory lift
    import dataclasses

    from smartrotor.physics.aero.hover import lift_deficiency, section_lift
    from smartrotor.physics.aero.theodorsen import loewy_function, theodorsen_function
    omega, freq, lam = 100.0, 300.0, 0.04
    model = assemble_blade(uniform_sections(0.8, 7, 0.3, 20.0, 3.0, 8e-5), omega)
    aero = HoverAero(radius=0.8, n_blades=2, chord=0.076, lift_slope=5.7, root_cutout=0.17,
                     ac_aft_of_elastic_axis=0.004, elastic_axis_from_leading_edge=0.015,
                     apparent_mass=True, lift_deficiency=kind)
    qs = section_lift(model, aero, sea_level())
    circ = section_lift(model, aero, sea_level(), apparent_mass=False)
    new = section_lift(model, aero, sea_level(), frequency=freq, inflow=lam)
    rng = np.random.default_rng(3)
    amp = rng.normal(size=qs.lift_u.shape[1]) + 1j * rng.normal(size=qs.lift_u.shape[1])

    def harmonic(s):
        return (s.lift_u + 1j * freq * s.lift_udot - freq**2 * s.lift_uddot) @ amp

    k = freq * 0.038 / (omega * qs.radii)
    c_ref = (theodorsen_function(k) if kind == "theodorsen"
             else loewy_function(k, freq / omega, 2 * math.pi * lam * 0.8 / 0.038))
    np.testing.assert_allclose(lift_deficiency(aero, omega, qs.radii, freq, lam), c_ref)
    expected = c_ref * harmonic(circ) + (harmonic(qs) - harmonic(circ))
    np.testing.assert_allclose(harmonic(new), expected, rtol=1e-12,
                               atol=1e-12 * np.abs(expected).max())
    np.testing.assert_array_equal(new.moment_udot, qs.moment_udot)
    np.testing.assert_array_equal(new.moment_uddot, qs.moment_uddot)
    # quasi-steady at zero frequency, and the paper's setting ignores the frequency
    q0 = section_lift(model, aero, sea_level(), frequency=None, inflow=lam)
    np.testing.assert_array_equal(q0.lift_udot, qs.lift_udot)
    paper = dataclasses.replace(aero, lift_deficiency="quasi-steady")
    np.testing.assert_array_equal(section_lift(model, paper, sea_level(), frequency=freq).lift_u,
                                  section_lift(model, paper, sea_level()).lift_u)


def test_loewy_deficiency_needs_the_inflow():
    from smartrotor.physics.aero.hover import lift_deficiency
    aero = HoverAero(radius=0.8, n_blades=2, chord=0.076, lift_slope=5.7, root_cutout=0.17,
                     lift_deficiency="loewy")
    with pytest.raises(InputError, match="inflow"):
        lift_deficiency(aero, 100.0, np.array([0.5]), 300.0, None)
    with pytest.raises(InputError, match="unknown"):
        lift_deficiency(HoverAero(radius=0.8, n_blades=2, chord=0.076, lift_slope=5.7,
                                  root_cutout=0.17, lift_deficiency="wagner"),
                        100.0, np.array([0.5]), 300.0, 0.05)
