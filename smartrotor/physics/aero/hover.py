"""Hover aerodynamics of the elastic blade: BEMT inflow, quasi-steady airloads, steady response.

The paper obtains the rotor-blade airloads "using quasisteady aerodynamics with linear inflow
assumption" (Koratkar & Chopra 2000, sec. III.C).  Here:

- **Inflow** -- blade-element momentum theory (BEMT) for hover with Prandtl's tip-loss factor
  (Leishman 2006, eqs. 3.126 and 3.131): for each annulus at ``r = x/R``::

      lambda(r) = sigma a / (16 F) [sqrt(1 + 32 F theta r / (sigma a)) - 1],
      F = (2/pi) arccos(exp(-f)),  f = (N_b/2) (1 - r) / lambda,

  iterated for ``F``; the inflow is then *frozen* for the perturbation loads (linear inflow: no
  dynamic-inflow state).
- **Section loads** (quasi-steady, attached flow), ``U = Omega x`` the in-plane velocity::

      alpha = theta + phi - lambda Omega R / U - wdot / U + d_34 phidot / U
      L'    = 1/2 rho c a U^2 alpha              (at the aerodynamic centre)
      M'_EA = 1/2 rho U^2 c^2 c_mac - x_A L' - pi rho b^3 U phidot

  with ``d_34`` the distance from the elastic axis aft to the three-quarter chord (pitch-rate
  term of Theodorsen's lift with C(k) = 1), ``x_A`` the aerodynamic centre aft of the elastic
  axis, ``b = c/2`` and ``-pi rho b^3 U phidot`` the quasi-steady pitch damping about the
  quarter chord (Theodorsen's non-circulatory moment, apparent-mass terms dropped).
- **Compressibility** -- Prandtl-Glauert factor on the lift slope, ``a / sqrt(1 - M^2)`` with
  ``M = Omega x / a_sound`` (switch ``analysis.blade_compressibility``; the Mach rotor at 2050 rpm
  has M_tip = 0.58, i.e. +22 % tip lift slope, the Froude rotor M_tip = 0.25, +3 %).
- **Apparent mass** -- Theodorsen's noncirculatory section loads (switch
  ``analysis.blade_apparent_mass``), with the plunge ``h = -w`` and pitch ``phi`` about the
  elastic axis at ``a`` semichords aft of mid-chord::

      L'_nc    = pi rho b^2 (-w'' + U phidot - b a phi'')            (at the elastic axis)
      M'_nc,EA = pi rho b^2 (-b a w'' - b^2 (1/8 + a^2) phi'')        (added to the pitch damping)

- **Lift deficiency** (switch ``analysis.blade_lift_deficiency``; default ``quasi-steady``,
  ``C = 1`` as in the paper): the circulatory lift ``L'_c = 1/2 rho c a U^2 alpha`` times
  Theodorsen's ``C(k)`` or Loewy's ``C'(k, m, h)`` (returning wake of one active blade, layer
  spacing ``h = 2 pi lambda R / b``), ``k = omega b / U`` at each section, at the *drive*
  frequency ``omega``.  As a time-domain system this is the frequency-matched equivalent
  ``L'_c(t) = F L'_qs(t) + (G / omega) dL'_qs/dt`` (``C = F + i G``): exact for the harmonic at
  ``omega``, the loads of other harmonics (friction, bias) and the eigenvalues of the stability
  check carry the deficiency of ``omega`` (the k-method's approximation).

The perturbation loads are element-integrated matrices consistent with the 7-DOF blade element,
defined so that the aerodynamic generalised force is ``f - A_K u - A_C u' - A_M u''``; the blade
equations become ``(M + A_M) u'' + (C + A_C) u' + (K + A_K) u = f``.

References
----------
Leishman, J. G., *Principles of Helicopter Aerodynamics*, 2nd ed., CUP 2006, sec. 3.3 (BEMT,
Prandtl tip loss).  Theodorsen, T., NACA Report 496, 1935 (quasi-steady pitch-rate terms and the
noncirculatory loads).  Glauert, H., Proc. R. Soc. A 118, 1928 (compressibility factor).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from smartrotor.config import BLADE_LIFT_DEFICIENCY, Rotor
from smartrotor.errors import InputError
from smartrotor.physics.aero.theodorsen import loewy_function, theodorsen_function
from smartrotor.physics.environment import Atmosphere, sea_level
from smartrotor.physics.structure.blade import (
    BladeModel,
    blade_model,
    element_dofs,
    interpolation,
    propeller_moment_load,
)
from smartrotor.physics.structure.fem import Array, gauss_points, hermite, lagrange_quadratic

#: largest collective pitch accepted [rad] (attached-flow, small-angle theory)
MAX_COLLECTIVE = math.radians(30.0)


@dataclass(frozen=True)
class HoverAero:
    """Aerodynamic description of the blade (SI).

    Attributes
    ----------
    radius : float
        Rotor radius R [m].
    n_blades : int
        Number of blades N_b.
    chord : float
        Chord c [m].
    lift_slope : float
        Incompressible lift-curve slope a [1/rad].
    root_cutout : float
        Radius where the lifting blade begins [m].
    twist : float
        Linear twist, root cutout to tip [rad]; collective is the pitch at 0.75R.
    ac_aft_of_elastic_axis : float
        x_A [m].
    elastic_axis_from_leading_edge : float
        x_EA [m].
    moment_coefficient : float
        c_mac, pitching moment about the aerodynamic centre (0 for NACA 0012).
    compressible : bool
        Prandtl-Glauert lift slope by default (``analysis.blade_compressibility``).
    apparent_mass : bool
        Noncirculatory section loads (``analysis.blade_apparent_mass``).
    lift_deficiency : {"quasi-steady", "theodorsen", "loewy"}
        Lift deficiency of the circulatory lift (``analysis.blade_lift_deficiency``).
    """

    radius: float
    n_blades: int
    chord: float
    lift_slope: float
    root_cutout: float
    twist: float = 0.0
    ac_aft_of_elastic_axis: float = 0.0
    elastic_axis_from_leading_edge: float = 0.0
    moment_coefficient: float = 0.0
    compressible: bool = False
    apparent_mass: bool = False
    lift_deficiency: str = "quasi-steady"

    @property
    def elastic_axis_semichords(self) -> float:
        """Elastic axis ``a`` in semichords aft of mid-chord [-] (Theodorsen's pitch axis)."""
        b = 0.5 * self.chord
        return (self.elastic_axis_from_leading_edge - b) / b

    @property
    def solidity(self) -> float:
        """Rotor solidity sigma = N_b c / (pi R) [-]."""
        return self.n_blades * self.chord / (math.pi * self.radius)

    @property
    def three_quarter_chord_aft_of_elastic_axis(self) -> float:
        """d_34: three-quarter-chord point aft of the elastic axis [m]."""
        return 0.75 * self.chord - self.elastic_axis_from_leading_edge

    def rigid_pitch(self, collective: float) -> Callable[[Array], Array]:
        """Rigid pitch theta(x) [rad] at radius x [m]: collective at 0.75R plus linear twist."""
        span = self.radius - self.root_cutout

        def theta(x: Array) -> Array:
            return collective + self.twist * (np.asarray(x) - 0.75 * self.radius) / span

        return theta


def hover_aero(rotor: Rotor) -> HoverAero:
    """Aerodynamic description of a configured rotor blade."""
    return HoverAero(radius=rotor.rotor.radius, n_blades=rotor.rotor.n_blades,
                     chord=rotor.rotor.chord, lift_slope=rotor.airfoil.lift_slope,
                     root_cutout=rotor.rotor.root_cutout, twist=rotor.rotor.twist,
                     ac_aft_of_elastic_axis=rotor.blade.ac_aft_of_elastic_axis,
                     elastic_axis_from_leading_edge=rotor.blade.elastic_axis_from_leading_edge,
                     compressible=rotor.analysis.blade_compressibility,
                     apparent_mass=rotor.analysis.blade_apparent_mass,
                     lift_deficiency=rotor.analysis.blade_lift_deficiency)


def _check_speed(omega: float) -> None:
    if not (math.isfinite(omega) and omega > 0):
        raise InputError(f"rotor speed must be > 0 for hover aerodynamics (got {omega!r} rad/s)")


def _check_collective(collective: float) -> None:
    if not (math.isfinite(collective) and abs(collective) <= MAX_COLLECTIVE):
        raise InputError(f"collective pitch must lie within +-30 deg (got "
                         f"{math.degrees(collective):.4g} deg)")


def lift_slope(aero: HoverAero, omega: float, x: Array, atmosphere: Atmosphere,
               compressible: bool | None = None) -> Array:
    """Section lift slope at radii ``x`` [m], with optional Prandtl-Glauert correction [1/rad].

    ``compressible`` None takes the setting of ``aero``.

    Raises
    ------
    InputError
        If ``compressible`` and the section Mach number reaches 1.
    """
    x = np.asarray(x, dtype=float)
    a = np.full_like(x, aero.lift_slope)
    if compressible is None:
        compressible = aero.compressible
    if not compressible:
        return a
    mach = omega * x / atmosphere.speed_of_sound
    if np.any(mach >= 0.95):
        raise InputError(f"section Mach number {float(np.max(mach)):.3g} is beyond the "
                         "Prandtl-Glauert range (< 0.95)")
    return a / np.sqrt(1.0 - mach**2)


def prandtl_tip_loss(r: Array, inflow: Array, n_blades: int) -> Array:
    """Prandtl tip-loss factor ``F = (2/pi) arccos(exp(-(N_b/2)(1 - r)/lambda))`` (hover).

    Parameters
    ----------
    r : ndarray
        Non-dimensional radius x/R.
    inflow : ndarray
        Local inflow ratio lambda (> 0).
    n_blades : int
        Number of blades.
    """
    f = 0.5 * n_blades * (1.0 - np.asarray(r)) / np.maximum(np.abs(inflow), 1e-12)
    return (2.0 / math.pi) * np.arccos(np.clip(np.exp(-f), 0.0, 1.0))


def bemt_inflow(r: Array, theta: Array, solidity: float, lift_slope: Array | float,
                n_blades: int, tip_loss: bool = True, tol: float = 1e-12,
                max_iter: int = 200) -> Array:
    """Hover inflow ratio lambda(r) by blade-element momentum theory (Leishman eq. 3.131).

    Parameters
    ----------
    r : ndarray
        Non-dimensional radii x/R in (0, 1].
    theta : ndarray
        Local pitch angle [rad].
    solidity : float
        sigma [-].
    lift_slope : float or ndarray
        Local lift slope a [1/rad].
    n_blades : int
        N_b (tip loss).
    tip_loss : bool
        Apply Prandtl's tip-loss factor F (else F = 1).
    tol : float
        Convergence tolerance of the fixed-point iteration on lambda (with tip loss) [-].
    max_iter : int
        Iterations allowed.

    Returns
    -------
    ndarray
        lambda(r) = v_i / (Omega R).  A negative pitch gives the mirror-image (negative) inflow of
        the symmetric section.

    Notes
    -----
    Written as ``lambda = 2 theta r / (sqrt(1 + 32 F theta r / (sigma a)) + 1)``, which is
    regular as F -> 0 at the tip.
    """
    r = np.asarray(r, dtype=float)
    theta = np.asarray(theta, dtype=float)
    sa = solidity * np.asarray(lift_slope, dtype=float)
    sign, th = np.sign(theta), np.abs(theta)

    def lam_of(f: Array) -> Array:
        return 2.0 * th * r / (np.sqrt(1.0 + 32.0 * f * th * r / sa) + 1.0)

    lam = lam_of(np.ones_like(r))
    if tip_loss:
        for _ in range(max_iter):
            new = lam_of(prandtl_tip_loss(r, lam, n_blades))
            if np.max(np.abs(new - lam), initial=0.0) < tol:
                lam = new
                break
            lam = new
    return sign * lam


def uniform_inflow_hover(collective: float, solidity: float, lift_slope: float,
                         tol: float = 1e-14) -> tuple[float, float]:
    """Closed-form hover of an untwisted blade with uniform inflow (no tip loss, no cut-out).

    ``C_T/sigma = (a/6)(theta - 3 lambda/2)`` and ``lambda = sqrt(C_T/2)`` (Leishman eq. 3.60),
    solved exactly as a quadratic in lambda.

    Returns
    -------
    ct, inflow : float
        Thrust coefficient C_T and inflow ratio lambda.
    """
    k = solidity * lift_slope / 6.0
    # 2 lambda^2 = k (theta - 1.5 lambda)  ->  2 l^2 + 1.5 k l - k theta = 0
    lam = (-1.5 * k + math.sqrt(2.25 * k * k + 8.0 * k * abs(collective))) / 4.0
    lam = math.copysign(lam, collective)
    return 2.0 * lam * abs(lam), lam


# --------------------------------------------------------------------------------------------
# Element quadrature over the lifting span
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class _AeroPoints:
    x: Array          # (q,) radii [m]
    wt: Array         # (q,) quadrature weights [m]
    nw: Array         # (q, n_free) w rows
    nphi: Array       # (q, n_free) phi rows


def _aero_points(model: BladeModel, aero: HoverAero, npts: int = 6) -> _AeroPoints:
    nodes = model.nodes
    gx, gw = gauss_points(npts)
    xs, ws, rows_w, rows_p = [], [], [], []
    for e in range(len(nodes) - 1):
        x1, x2 = nodes[e], nodes[e + 1]
        lo = max(x1, aero.root_cutout)
        if lo >= x2:
            continue
        x = lo + gx * (x2 - lo)
        le = x2 - x1
        xi = (x - x1) / le
        nw, _, _ = hermite(xi, le)
        nphi, _ = lagrange_quadratic(xi, le)
        iw, ip = element_dofs(e)
        rw = np.zeros((npts, model.n_global))
        rp = np.zeros((npts, model.n_global))
        rw[:, iw] = nw
        rp[:, ip] = nphi
        xs.append(x)
        ws.append(gw * (x2 - lo))
        rows_w.append(rw[:, model.free])
        rows_p.append(rp[:, model.free])
    if not xs:
        raise InputError("no blade element lies outboard of the root cutout")
    return _AeroPoints(np.concatenate(xs), np.concatenate(ws), np.vstack(rows_w),
                       np.vstack(rows_p))


@dataclass(frozen=True)
class AeroMatrices:
    """Linearised quasi-steady aerodynamic matrices on the blade's free DOFs.

    The aerodynamic generalised force is ``-A_K u - A_C u' - A_M u''`` (plus the steady load of
    :func:`steady_hover`), so the blade equations read
    ``(M + A_M) u'' + (C + A_C) u' + (K + A_K) u = f``.

    Attributes
    ----------
    A_K : ndarray
        Aerodynamic stiffness (lift and moment from elastic twist) [N/m, N, N m].
    A_C : ndarray
        Aerodynamic damping (plunge velocity, pitch rate) [N s/m, ...].
    A_M : ndarray
        Apparent mass (noncirculatory acceleration loads; zero when switched off) [kg, ...].
    """

    A_K: Array
    A_C: Array
    A_M: Array


@dataclass(frozen=True)
class SectionLift:
    """Perturbation section loads at the blade's quadrature points, linear in the DOFs.

    ``l(r_q) = lift_u[q] @ u + lift_udot[q] @ u' + lift_uddot[q] @ u''`` [N/m], acting at the
    aerodynamic centre; the moment about the elastic axis is
    ``moment_udot[q] @ u' + moment_uddot[q] @ u''`` [N m/m] (quasi-steady pitch damping, and
    with apparent mass the noncirculatory moment, including the transfer of the noncirculatory
    lift from the elastic axis to the aerodynamic centre).

    Attributes
    ----------
    radii, weights : ndarray, shape (q,)
        Quadrature radii [m] and weights [m] over the lifting blade.
    lift_u, lift_udot, lift_uddot, moment_udot, moment_uddot : ndarray, shape (q, n)
        Rows on the free DOFs.
    w_rows, phi_rows : ndarray, shape (q, n)
        Interpolation of w and phi at the points.
    ac_aft_of_elastic_axis : float
        x_A [m] (the lift's arm: virtual displacement ``w - x_A phi``).
    """

    radii: Array
    weights: Array
    lift_u: Array
    lift_udot: Array
    lift_uddot: Array
    moment_udot: Array
    moment_uddot: Array
    w_rows: Array
    phi_rows: Array
    ac_aft_of_elastic_axis: float


def lift_deficiency(aero: HoverAero, omega: float, x: Array, frequency: float | None,
                    inflow: float | None = None) -> Array:
    """Lift deficiency ``C`` of the circulatory lift at radii ``x`` [m] (complex; 1 if none).

    Parameters
    ----------
    aero : HoverAero
        ``aero.lift_deficiency`` selects the function.
    omega : float
        Rotor speed [rad/s].
    x : ndarray
        Radii [m].
    frequency : float or None
        Drive frequency [rad/s]; None or 0: quasi-steady (``C = 1``).
    inflow : float, optional
        Inflow ratio ``lambda`` >= 0 (required for ``loewy``): wake layers ``2 pi lambda R``
        apart (0 at zero thrust: the layers in the rotor plane, Loewy's strongest deficiency).

    Raises
    ------
    InputError
        For an unknown setting, or ``loewy`` without an inflow ratio >= 0.
    """
    x = np.asarray(x, dtype=float)
    kind = aero.lift_deficiency
    if kind not in BLADE_LIFT_DEFICIENCY:
        raise InputError(f"unknown blade lift deficiency {kind!r} "
                         f"({', '.join(BLADE_LIFT_DEFICIENCY)})")
    if kind == "quasi-steady" or not frequency:
        return np.ones(x.shape, dtype=complex)
    b = 0.5 * aero.chord
    k = frequency * b / (omega * x)
    if kind == "theodorsen":
        return theodorsen_function(k)
    if inflow is None or not (math.isfinite(inflow) and inflow >= 0):
        raise InputError(f"Loewy's lift deficiency needs the inflow ratio (>= 0), got "
                         f"{inflow!r}")
    return loewy_function(k, frequency / omega, 2.0 * math.pi * inflow * aero.radius / b)


def section_lift(model: BladeModel, aero: HoverAero, atmosphere: Atmosphere | None = None,
                 compressible: bool | None = None, npts: int = 6,
                 apparent_mass: bool | None = None, frequency: float | None = None,
                 inflow: float | None = None) -> SectionLift:
    """Quasi-steady perturbation section loads of the elastic blade in hover (linear inflow).

    ``l = 1/2 rho c a [U^2 phi + U (-w' + d_34 phi')]`` with ``U = Omega r`` and the three-quarter
    chord point ``d_34`` aft of the elastic axis; the pitch-rate damping moment about the quarter
    chord ``-pi rho b^3 U phi'``; with ``apparent_mass`` Theodorsen's noncirculatory loads (module
    notes).  The inflow is frozen at trim (its perturbation is neglected).  ``compressible`` and
    ``apparent_mass`` None take the settings of ``aero``.  ``frequency`` [rad/s] is the drive
    frequency at which ``aero.lift_deficiency`` is evaluated (None: quasi-steady) and ``inflow``
    the inflow ratio of Loewy's wake spacing (:func:`lift_deficiency`): the circulatory lift
    ``l_c`` becomes ``F l_c + (G / omega) dl_c/dt``.
    """
    _check_speed(model.omega)
    atm = sea_level() if atmosphere is None else atmosphere
    nc = aero.apparent_mass if apparent_mass is None else apparent_mass
    p = _aero_points(model, aero, npts)
    u = model.omega * p.x
    a = lift_slope(aero, model.omega, p.x, atm, compressible)
    q = 0.5 * atm.density * aero.chord * a            # L' = q (U^2 alpha)
    d34 = aero.three_quarter_chord_aft_of_elastic_axis
    b = 0.5 * aero.chord
    lift_u = (q * u**2)[:, None] * p.nphi
    lift_udot = (q * u)[:, None] * (-p.nw + d34 * p.nphi)
    moment_udot = -(math.pi * atm.density * b**3 * u)[:, None] * p.nphi
    lift_uddot = np.zeros_like(lift_u)
    moment_uddot = np.zeros_like(lift_u)
    cd = lift_deficiency(aero, model.omega, p.x, frequency, inflow)
    if np.any(cd != 1.0):
        # frequency-matched C = F + iG on the circulatory lift: F l_c + (G / omega) dl_c/dt
        f_c = cd.real[:, None]
        g_c = (cd.imag / frequency)[:, None]
        lift_u, lift_udot, lift_uddot = (f_c * lift_u, f_c * lift_udot + g_c * lift_u,
                                         g_c * lift_udot)
    if nc:
        k = math.pi * atm.density * b * b
        ea = aero.elastic_axis_semichords
        xa = aero.ac_aft_of_elastic_axis
        nc_udot = (k * u)[:, None] * p.nphi                    # pi rho b^2 U phi'
        nc_uddot = k * (-p.nw - b * ea * p.nphi)               # pi rho b^2 (-w'' - b a phi'')
        lift_udot = lift_udot + nc_udot
        lift_uddot = lift_uddot + nc_uddot
        # noncirculatory moment about the EA, plus x_A L_nc: the lift rows act at the a.c.
        moment_udot = moment_udot + xa * nc_udot
        moment_uddot = k * (-b * ea * p.nw - b * b * (0.125 + ea * ea) * p.nphi) + xa * nc_uddot
    return SectionLift(p.x, p.wt, lift_u, lift_udot, lift_uddot, moment_udot, moment_uddot,
                       p.nw, p.nphi, aero.ac_aft_of_elastic_axis)


def aero_matrices(model: BladeModel, aero: HoverAero, atmosphere: Atmosphere | None = None,
                  compressible: bool | None = None, npts: int = 6,
                  apparent_mass: bool | None = None, frequency: float | None = None,
                  inflow: float | None = None) -> AeroMatrices:
    """Quasi-steady hover aerodynamic stiffness, damping and mass matrices (see module notes).

    The virtual work of the loads of :func:`section_lift`: the lift acts at the aerodynamic
    centre (rows ``w - x_A phi``), the moment on ``phi``.

    Parameters
    ----------
    model : BladeModel
        Assembled blade at the rotor speed ``model.omega`` (> 0).
    aero : HoverAero
        Blade aerodynamics.
    atmosphere : Atmosphere, optional
        Air; default ISA sea level.
    compressible : bool, optional
        Prandtl-Glauert correction of the lift slope (default: ``aero.compressible``).
    npts : int
        Gauss points per element.
    apparent_mass : bool, optional
        Noncirculatory loads (default: ``aero.apparent_mass``).
    frequency, inflow : float, optional
        Drive frequency [rad/s] and inflow ratio of the lift deficiency (:func:`section_lift`;
        None: quasi-steady).

    Returns
    -------
    AeroMatrices
    """
    sl = section_lift(model, aero, atmosphere, compressible, npts, apparent_mass, frequency,
                      inflow)
    gen = sl.w_rows - sl.ac_aft_of_elastic_axis * sl.phi_rows
    wt = sl.weights
    a_k = -np.einsum("q,qi,qj->ij", wt, gen, sl.lift_u)
    a_c = -np.einsum("q,qi,qj->ij", wt, gen, sl.lift_udot)
    a_c -= np.einsum("q,qi,qj->ij", wt, sl.phi_rows, sl.moment_udot)
    a_m = -np.einsum("q,qi,qj->ij", wt, gen, sl.lift_uddot)
    a_m -= np.einsum("q,qi,qj->ij", wt, sl.phi_rows, sl.moment_uddot)
    return AeroMatrices(a_k, a_c, a_m)


# --------------------------------------------------------------------------------------------
# Steady (trim) response in hover
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HoverTrim:
    """Steady hover solution of the elastic blade.

    Attributes
    ----------
    collective : float
        Collective pitch at 0.75R [rad].
    thrust_per_blade : float
        Steady thrust of one blade [N].
    thrust_coefficient : float
        Rotor C_T = N_b T / (rho pi R^2 (Omega R)^2).
    inflow_ratio : float
        Area-weighted mean BEMT inflow over the lifting annulus, lambda = v_i/(Omega R).
    u : ndarray
        Steady blade deflection on the free DOFs.
    tip_flap_deflection : float
        Elastic flap deflection at the tip relative to the clamp [m].
    tip_twist : float
        Elastic twist at the tip [rad] (positive nose up).
    radii : ndarray
        Quadrature radii of the load distribution [m].
    inflow : ndarray
        BEMT inflow lambda at ``radii``.
    lift : ndarray
        Section lift per length at ``radii`` [N/m].
    iterations : int
        Inflow-twist iterations performed.
    converged : bool
        Whether the inflow converged within ``tol``.
    """

    collective: float
    thrust_per_blade: float
    thrust_coefficient: float
    inflow_ratio: float
    u: Array
    tip_flap_deflection: float
    tip_twist: float
    radii: Array
    inflow: Array
    lift: Array
    iterations: int
    converged: bool


def steady_hover(model: BladeModel, aero: HoverAero, collective: float,
                 atmosphere: Atmosphere | None = None, tip_loss: bool = True,
                 compressible: bool | None = None, elastic: bool = True, npts: int = 6,
                 tol: float = 1e-10, max_iter: int = 50) -> HoverTrim:
    """Steady hover response: BEMT inflow, elastic twist and flap under steady airloads and CF.

    The steady blade equations ``(K + A_K) u = f_aero(theta, lambda) + f_prop(theta)`` are solved
    with the inflow frozen, then the inflow is recomputed with the elastically twisted pitch
    ``theta + phi(r)``; repeated until the inflow changes by less than ``tol``.

    Parameters
    ----------
    model : BladeModel
        Assembled blade at the rotor speed (> 0).
    aero : HoverAero
        Blade aerodynamics.
    collective : float
        Collective pitch at 0.75R [rad], within +-30 deg.
    atmosphere : Atmosphere, optional
        Air; default ISA sea level.
    tip_loss : bool
        Prandtl tip loss in the inflow.
    compressible : bool, optional
        Prandtl-Glauert on the lift slope (default: ``aero.compressible``).
    elastic : bool
        Include the elastic twist in the airloads (False: rigid blade for the loads).
    npts : int
        Gauss points per element.
    tol : float
        Convergence tolerance on the inflow ratio.
    max_iter : int
        Iteration limit.

    Returns
    -------
    HoverTrim
    """
    _check_speed(model.omega)
    _check_collective(collective)
    atm = sea_level() if atmosphere is None else atmosphere
    p = _aero_points(model, aero, npts)
    omega, radius = model.omega, aero.radius
    u_in = omega * p.x
    a = lift_slope(aero, omega, p.x, atm, compressible)
    q = 0.5 * atm.density * aero.chord * a
    theta = aero.rigid_pitch(collective)(p.x)
    xa = aero.ac_aft_of_elastic_axis
    gen = p.nw - xa * p.nphi
    m_ac = 0.5 * atm.density * u_in**2 * aero.chord**2 * aero.moment_coefficient
    f_fixed = propeller_moment_load(model, aero.rigid_pitch(collective), npts) \
        + p.nphi.T @ (p.wt * m_ac)
    k_sys = model.K + (aero_matrices(model, aero, atm, compressible, npts).A_K if elastic
                       else 0.0)
    lu = scipy.linalg.lu_factor(k_sys)
    r_nd = p.x / radius
    u = np.zeros(model.n_dof)
    lam = np.zeros_like(p.x)
    iterations, converged = 0, False
    while iterations < max_iter and not converged:
        iterations += 1
        phi = p.nphi @ u if elastic else 0.0
        new = bemt_inflow(r_nd, theta + phi, aero.solidity, a, aero.n_blades, tip_loss)
        converged = bool(np.max(np.abs(new - lam)) < tol)
        lam = new
        lift_rigid = q * u_in**2 * (theta - lam / r_nd)
        u = scipy.linalg.lu_solve(lu, gen.T @ (p.wt * lift_rigid) + f_fixed)
    phi = p.nphi @ u if elastic else 0.0
    lift = q * u_in**2 * (theta + phi - lam / r_nd)
    thrust = float(np.sum(p.wt * lift))
    ct = aero.n_blades * thrust / (atm.density * math.pi * radius**2 * (omega * radius) ** 2)
    annulus = 2.0 * r_nd * p.wt / radius
    tip = interpolation(model, model.nodes[-1])
    return HoverTrim(collective=float(collective), thrust_per_blade=thrust,
                     thrust_coefficient=float(ct),
                     inflow_ratio=float(np.sum(annulus * lam) / np.sum(annulus)),
                     u=u, tip_flap_deflection=float(tip.w @ u), tip_twist=float(tip.phi @ u),
                     radii=p.x, inflow=lam, lift=lift, iterations=iterations,
                     converged=converged)


def hover_trim(rotor: Rotor, omega: float | None = None, collective: float = 0.0,
               atmosphere: Atmosphere | None = None, tip_loss: bool = True,
               compressible: bool | None = None, n_elements: int | None = None) -> HoverTrim:
    """Steady hover of a configured rotor (builds the blade model, then :func:`steady_hover`).

    Parameters
    ----------
    rotor : Rotor
        Configuration.
    omega : float, optional
        Rotor speed [rad/s]; default the operating speed.
    collective : float
        Collective pitch at 0.75R [rad].
    atmosphere : Atmosphere, optional
        Air; default ISA sea level.
    tip_loss : bool
        See :func:`steady_hover`.
    compressible : bool, optional
        See :func:`steady_hover` (default: the configuration's ``analysis.blade_compressibility``).
    n_elements : int, optional
        Blade elements; default from the configuration.
    """
    omega = rotor.rotor.operating_speed if omega is None else omega
    _check_speed(omega)
    _check_collective(collective)
    return steady_hover(blade_model(rotor, omega, n_elements), hover_aero(rotor), collective,
                        atmosphere, tip_loss, compressible)
