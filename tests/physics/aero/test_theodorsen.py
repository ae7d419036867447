"""Theodorsen constants and exact loads against closed forms, integrals and published values.

Reference values: /work/shared/reference/physics-and-methods.md §§2-3 (copied here), which quote
NACA Report 496 and thin-airfoil theory.
"""

import numpy as np
import pytest
from scipy.integrate import quad

from smartrotor.errors import InputError
from smartrotor.physics.aero.theodorsen import (
    flap_constants,
    flap_loads,
    harmonic_loads,
    hinge_position,
    loewy_function,
    theodorsen_function,
)

# values at e = 0.6, a = 0 (physics-and-methods.md §2)
TABLE_E06 = {"F1": -0.07296, "F3": -0.02199, "F4": -0.44730, "F5": -0.60967, "F7": 0.01346,
             "F8": 0.09771, "F9": 0.08533, "F10": 1.72730, "F11": 0.93454, "F12": 0.03995,
             "F13": 0.01516}  # fmt: skip


def test_constants_match_published_table():
    F = flap_constants(0.6, 0.0)
    for name, value in TABLE_E06.items():
        assert getattr(F, name) == pytest.approx(value, abs=6e-6), name


@pytest.mark.parametrize("e", [-0.8, -0.3, 0.0, 0.4, 0.6, 0.9])
def test_constants_integral_identities(e):
    F = flap_constants(e)
    opts = {"epsabs": 1e-13, "epsrel": 1e-13, "limit": 200}
    # integrable singularity at x = 1: use the algebraic weight (1-x)^-1/2
    f10 = quad(lambda x: np.sqrt(1 + x), e, 1, weight="alg", wvar=(0, -0.5), **opts)[0]
    f11 = 2 * quad(lambda x: (x - e) * np.sqrt(1 + x), e, 1, weight="alg", wvar=(0, -0.5),
                   **opts)[0]  # fmt: skip
    f12 = 2 * quad(lambda x: (x - e) / np.sqrt(1 + x), e, 1, weight="alg", wvar=(0, 0.5),
                   **opts)[0]  # fmt: skip
    f4 = -2 * quad(lambda x: np.sqrt(1 - x * x), e, 1, **opts)[0]
    f1 = -2 * quad(lambda x: (x - e) * np.sqrt(1 - x * x), e, 1, **opts)[0]
    assert F.F10 == pytest.approx(f10, abs=1e-9)
    assert F.F11 == pytest.approx(f11, abs=1e-9)
    assert F.F12 == pytest.approx(f12, abs=1e-9)
    assert F.F4 == pytest.approx(f4, abs=1e-9)
    assert F.F1 == pytest.approx(f1, abs=1e-9)


@pytest.mark.parametrize("e", [-0.5, 0.2, 0.6])
def test_constants_closed_form_relations(e):
    # F6 = F2, F9 = (s^3/3 + a F4)/2, F13 = -(F7 + (e-a) F1)/2, F14 = 1/16 + a e/2 (NACA 496)
    a = -0.3
    F = flap_constants(e, a)
    s = np.sqrt(1 - e * e)
    assert F.F6 == F.F2
    assert F.F9 == pytest.approx(0.5 * (s**3 / 3 + a * F.F4), abs=1e-12)
    assert F.F13 == pytest.approx(-0.5 * (F.F7 + (e - a) * F.F1), abs=1e-12)
    assert F.F14 == pytest.approx(1 / 16 + a * e / 2, abs=1e-12)


def test_theodorsen_function_values():
    ref = {0.05: 0.9090 - 0.1306j, 0.1: 0.8319 - 0.1723j, 0.2: 0.7276 - 0.1886j,
           0.3: 0.6650 - 0.1793j, 0.5: 0.5979 - 0.1507j, 1.0: 0.5394 - 0.1003j}  # fmt: skip
    ks = np.array(list(ref))
    C = theodorsen_function(ks)
    assert np.max(np.abs(C - np.array(list(ref.values())))) < 1e-4
    assert theodorsen_function(0.0) == 1.0


def test_loewy_function_far_wake_is_theodorsen():
    # Loewy (1957): W -> 0 as the layer spacing grows; the single-wake limit is Theodorsen's C(k)
    k = np.array([0.0, 0.05, 0.2, 0.5, 1.0])
    for m in (1.0, 2.5, 3.0):
        np.testing.assert_allclose(loewy_function(k, m, 1e4), theodorsen_function(k),
                                   rtol=0, atol=1e-12)


def test_loewy_function_limits_of_coincident_layers():
    # h -> 0 (closed forms from the definition, Johnson 1980 sec. 10.6.3): at an integer
    # frequency ratio W -> inf and C' -> J1 / (J1 + i J0); at a half-integer W = -1/2 and, with
    # H_n = J_n - i Y_n, C' = -i Y1 / (Y0 - i Y1)
    from scipy.special import jv, yv
    k = np.array([0.05, 0.2, 0.5])
    np.testing.assert_allclose(loewy_function(k, 3.0, 0.0), jv(1, k) / (jv(1, k) + 1j * jv(0, k)),
                               rtol=1e-12)
    np.testing.assert_allclose(loewy_function(k, 2.5, 0.0),
                               -1j * yv(1, k) / (yv(0, k) - 1j * yv(1, k)), rtol=1e-12)
    # and continuously from small spacings
    np.testing.assert_allclose(loewy_function(k, 3.0, 1e-9), loewy_function(k, 3.0, 0.0),
                               rtol=1e-6)


def test_loewy_function_returning_wake_deepens_the_deficiency_in_phase():
    # layers returning in phase (integer m) cut the circulatory lift below Theodorsen's; out of
    # phase (half-integer m) they raise it above (Loewy 1957, Fig. 4)
    k, h = np.array([0.1, 0.2, 0.3]), 5.0
    assert np.all(np.abs(loewy_function(k, 3.0, h)) < np.abs(theodorsen_function(k)))
    assert np.all(np.abs(loewy_function(k, 3.5, h)) > np.abs(theodorsen_function(k)))
    assert loewy_function(0.0, 3.0, h) == 1.0
    with pytest.raises(InputError):
        loewy_function(0.1, 3.0, -1.0)
    with pytest.raises(InputError):
        loewy_function(-0.1, 3.0, 1.0)


def test_steady_flap_loads_match_thin_airfoil():
    # physics-and-methods.md §2: e = 0.6: c_l 3.4546, c_m,c/4 -0.6400, c_h -0.036915
    L = flap_loads(0.0, 0.2)
    assert L.lift.real == pytest.approx(3.4546, abs=1e-4)
    assert L.moment.real == pytest.approx(-0.6400, abs=1e-4)
    assert L.hinge.real == pytest.approx(-0.036915, abs=1e-6)


def test_circulatory_hinge_proportional_to_circulatory_lift():
    # physics-and-methods.md §3: c_h^c = -(F12/4 pi) c_l^c; steady pitch is purely circulatory
    F = flap_constants(hinge_position(0.2), -0.5)
    L = harmonic_loads(0.0, 0.2, axis=-0.5, alpha=1.0)
    assert L.hinge == pytest.approx(-F.F12 / (4 * np.pi) * L.lift, rel=1e-12)


@pytest.mark.parametrize("k", [0.0, 0.1, 0.7])
def test_moment_transfer_between_axes(k):
    # flap motion only: M_a = M_c/4 + (a + 1/2) b L, i.e. c_m,a = c_m,c/4 + (a + 1/2) c_l / 2
    Lq = flap_loads(k, 0.25, axis=-0.5)
    for a in (-0.2, 0.0, 0.35):
        La = flap_loads(k, 0.25, axis=a)
        assert La.moment == pytest.approx(Lq.moment + (a + 0.5) * Lq.lift / 2, abs=1e-12)
        assert La.hinge == pytest.approx(Lq.hinge, abs=1e-12)


def test_pitch_loads_thin_airfoil_steady():
    # flat plate: c_l = 2 pi alpha, c_m,c/4 = 0, c_h = -F12 alpha / 2 (from Delta c_p =
    # 4 alpha sqrt((1-x)/(1+x)) integrated about the hinge)
    e = hinge_position(0.2)
    ch = -quad(lambda x: 4 * (x - e) * np.sqrt((1 - x) / (1 + x)), e, 1)[0] / 4
    L = harmonic_loads(0.0, 0.2, axis=-0.5, alpha=1.0)
    assert L.lift == pytest.approx(2 * np.pi)
    assert abs(L.moment) < 1e-12
    assert L.hinge.real == pytest.approx(ch, rel=1e-9)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.1, 1.5, float("nan")])
def test_bad_flap_chord_ratio(bad):
    with pytest.raises(InputError, match="flap_chord_ratio"):
        flap_loads(0.1, bad)


def test_negative_reduced_frequency():
    with pytest.raises(InputError, match="reduced frequency"):
        theodorsen_function(-0.1)
