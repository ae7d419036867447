"""Flap hinge moments other than the aerodynamic one (paper eqs. 25-27, Fig. 5).

Sign convention: every function returns the moment *acting on the flap*, positive in the sense of
delta (trailing edge down), as the aerodynamic hinge moment.  The paper writes the magnitudes
(``h_I = I_delta delta''``, ``h_CF = M Omega^2 D x_cg delta``); acting on the flap they resist the
motion, hence the minus signs here.  Through the linkage (eq. 15) a hinge moment h loads the
bender tip with ``F = h / d`` in the sense of w (see ``smartrotor.physics.structure.bender``).

- Inertial (eq. 25): ``h_I = -I_delta delta''``.
- Propeller (eq. 26): the chordwise component of the centrifugal acceleration of a flap element,
  ``Omega^2 X`` with X its chordwise distance from the plane through the rotation axis and the
  feathering axis, acts on the element's height ``-xi sin(delta)`` above the hinge line (xi its
  distance aft of the hinge).  Summed over the flap (small delta)::

      h_CF = -Omega^2 delta int (x_h + xi) xi dm = -Omega^2 delta (M D x_cg + I_cg)

  with ``x_h`` the hinge's and ``D = x_h + x_cg`` the c.g.'s chordwise distance from the feathering
  axis and ``I_cg = I_delta - M x_cg^2`` the flap's own inertia about its c.g.  The paper's eq. 26
  keeps ``M D x_cg`` only (a point-mass flap); the ``I_cg Omega^2`` term is included by default
  (``include_own_inertia``): 5 % of the total for the Froude flap, 19 % for the Mach flap
  (whose c.g. is close to the hinge).
- Friction (eq. 27): the radial centrifugal force ``M Omega^2 R`` presses the flap's hinge-tube
  end face (annulus r1..r2) on the blade, uniformly; the Coulomb shear ``mu p`` at radius r gives
  ``|h_f| = mu M Omega^2 R (2/3)(r2^3 - r1^3)/(r2^2 - r1^2)``, opposing the flap rate.  With the
  thrust bearing fitted the annulus is the bearing's (bore/OD) and mu the bearing's.

This module owns the friction of the hinge as a whole: the magnitude law above
(:func:`flap_friction_magnitude`), the sign law and its regularisation (:class:`CoulombFriction`,
``-|h_f| sgn(delta')`` with ``sgn`` regularised as ``tanh(delta'/eps)``) and the term the coupled
model hands to the solvers (:func:`hinge_friction`).  The solvers in :mod:`smartrotor.physics.solve`
consume any term with the same interface (:class:`smartrotor.physics.solve.system.FrictionTerm`)
and choose the regularisation width; they know nothing of hinges.

References
----------
Koratkar & Chopra (2000), sec. III.B, eqs. 25-27 and Fig. 5.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from smartrotor.config import Rotor
from smartrotor.errors import InputError

Array = NDArray[np.float64]


def inertial_hinge_moment(inertia: float, delta_ddot: ArrayLike) -> Array:
    """Inertial hinge moment on the flap, ``-I_delta delta''`` (paper eq. 25) [N m].

    Parameters
    ----------
    inertia : float
        Flap mass moment of inertia about the hinge I_delta [kg m^2].
    delta_ddot : array_like
        Flap angular acceleration [rad/s^2].
    """
    return -inertia * np.asarray(delta_ddot, dtype=float)


def hinge_offset_from_feathering_axis(rotor: Rotor) -> float:
    """Chordwise distance x_h of the flap hinge aft of the feathering (elastic) axis [m].

    The hinge is at the flap's leading edge, ``(1 - E) c`` aft of the blade leading edge
    (Theodorsen's e = 1 - 2E).
    """
    c = rotor.rotor.chord
    return (1.0 - rotor.flap.chord_ratio) * c - rotor.blade.elastic_axis_from_leading_edge


def flap_cg_from_feathering_axis(rotor: Rotor) -> float:
    """Chordwise distance D of the flap c.g. aft of the feathering axis (paper eq. 26) [m]."""
    return hinge_offset_from_feathering_axis(rotor) + rotor.flap.cg_aft_of_hinge


def propeller_stiffness(mass: float, omega: float, cg_from_feathering_axis: float,
                        cg_aft_of_hinge: float, own_inertia: float = 0.0) -> float:
    """Propeller (centrifugal) hinge stiffness ``Omega^2 (M D x_cg + I_cg)`` [N m/rad].

    Parameters
    ----------
    mass : float
        Flap mass M_flap [kg].
    omega : float
        Rotor speed [rad/s].
    cg_from_feathering_axis : float
        D, chordwise distance of the flap c.g. aft of the feathering axis [m].
    cg_aft_of_hinge : float
        x_cg, flap c.g. aft of the hinge [m].
    own_inertia : float
        Flap inertia about its own c.g. I_cg [kg m^2] (0 gives the paper's eq. 26).
    """
    return omega**2 * (mass * cg_from_feathering_axis * cg_aft_of_hinge + own_inertia)


def flap_propeller_stiffness(rotor: Rotor, omega: float, include_own_inertia: bool = True) -> float:
    """Propeller hinge stiffness of a configured flap [N m/rad] (see module notes)."""
    f = rotor.flap
    own = f.inertia_about_hinge - f.mass * f.cg_aft_of_hinge**2 if include_own_inertia else 0.0
    return propeller_stiffness(f.mass, omega, flap_cg_from_feathering_axis(rotor),
                               f.cg_aft_of_hinge, max(own, 0.0))


def propeller_hinge_moment(rotor: Rotor, omega: float, delta: ArrayLike,
                           include_own_inertia: bool = True) -> Array:
    """Propeller hinge moment on the flap, ``-Omega^2 (M D x_cg + I_cg) delta`` (eq. 26) [N m].

    Parameters
    ----------
    rotor : Rotor
        Configuration (flap mass, c.g., inertia; chord, flap chord ratio, elastic axis).
    omega : float
        Rotor speed [rad/s].
    delta : array_like
        Flap deflection [rad] (small).
    include_own_inertia : bool
        Include the flap's own inertia term I_cg Omega^2 (default) or not (paper eq. 26).
    """
    k = flap_propeller_stiffness(rotor, omega, include_own_inertia)
    return -k * np.asarray(delta, dtype=float)


def friction_moment_magnitude(mu: float, mass: float, omega: float, radius: float,
                              inner_radius: float, outer_radius: float) -> float:
    """Coulomb friction hinge moment magnitude, paper eq. 27 in closed form [N m].

    ``mu M Omega^2 R (2/3)(r2^3 - r1^3)/(r2^2 - r1^2)``: the radial centrifugal force spread
    uniformly over the contact annulus r1..r2, each element contributing ``mu p r dA``.

    Parameters
    ----------
    mu : float
        Friction coefficient [-].
    mass : float
        Flap mass [kg].
    omega : float
        Rotor speed [rad/s].
    radius : float
        Radius of the flap mid-span R [m].
    inner_radius, outer_radius : float
        Contact annulus r1 < r2 [m].
    """
    if mu < 0 or mass < 0 or radius < 0:
        raise InputError("friction: mu, mass and radius must be >= 0")
    if not 0 <= inner_radius < outer_radius:
        raise InputError(f"friction: need 0 <= r1 < r2 (got r1={inner_radius!r}, "
                         f"r2={outer_radius!r})")
    r1, r2 = inner_radius, outer_radius
    return (mu * mass * omega**2 * radius * (2.0 / 3.0) * (r2**3 - r1**3) / (r2**2 - r1**2))


def flap_friction_magnitude(rotor: Rotor, omega: float, bearing: bool | None = None,
                            mu: float | None = None) -> float:
    """Friction hinge moment magnitude of a configured flap [N m].

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s].
    bearing : bool, optional
        Thrust bearing fitted (default ``friction.bearing_installed``): bearing annulus and
        ``mu_bearing``; else the hinge-tube annulus and ``mu_no_bearing``.
    mu : float, optional
        Override the friction coefficient.
    """
    f, fr = rotor.flap, rotor.friction
    fitted = fr.bearing_installed if bearing is None else bearing
    if fitted:
        r1, r2, m = f.bearing_inner_radius, f.bearing_outer_radius, fr.mu_bearing
    else:
        r1, r2, m = f.hinge_tube_inner_radius, f.hinge_tube_outer_radius, fr.mu_no_bearing
    m = m if mu is None else mu
    return friction_moment_magnitude(m, f.mass, omega, rotor.flap_radius, r1, r2)


@dataclass(frozen=True)
class CoulombFriction:
    """Coulomb friction ``-h sgn(s . q')`` on one coordinate of a system (paper eq. 27).

    The friction term of the hinge in the form the solvers consume
    (:class:`smartrotor.physics.solve.system.FrictionTerm`): the generalised force on ``q`` is
    ``-s h sgn(v)`` with the rubbing rate ``v = s . q'``.  ``sgn`` is regularised as
    ``tanh(v / width)``; the solver sets the width (continuation towards the exact law) and
    treats sticking (``|moment| < h`` at zero rate) itself.

    Attributes
    ----------
    selector : ndarray, shape (n,)
        Row giving the rubbing coordinate (the flap angle [rad]) from ``q``.
    magnitude : float
        Friction moment magnitude ``h`` [N m] (in the units of the generalised force of
        ``s . q``).
    """

    selector: Array
    magnitude: float

    def sign(self, rate: Array, width: float) -> Array:
        """Regularised ``sgn(rate)``: ``tanh(rate / width)`` [-].

        Parameters
        ----------
        rate : ndarray
            Rubbing rate ``s . q'`` [rad/s].
        width : float
            Regularisation width [rad/s] (> 0); the exact law is the limit ``width -> 0``.
        """
        return np.tanh(rate / width)

    def sign_slope(self, rate: Array, width: float) -> Array:
        """Return the derivative of :meth:`sign` with respect to the rate [s/rad]."""
        th = np.tanh(rate / width)
        return (1.0 - th**2) / width

    def rate_of_sign(self, sign: Array, width: float) -> Array:
        """Inverse of :meth:`sign`: the rate at which the regularised sign is ``sign`` [rad/s].

        ``width * artanh(sign)`` for ``|sign| < 1`` (the rate of a joint that holds a moment
        below the Coulomb limit).
        """
        return width * np.arctanh(sign)

    def with_magnitude(self, magnitude: float) -> CoulombFriction:
        """Return the same term with another moment magnitude [N m]."""
        return dataclasses.replace(self, magnitude=float(magnitude))


def hinge_friction(rotor: Rotor, omega: float, selector: Array, bearing: bool | None = None,
                   mu: float | None = None) -> tuple[CoulombFriction, ...]:
    """Return the hinge friction term of a configured flap at a rotor speed (eq. 27).

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s]; no friction at 0 (the normal force is centrifugal).
    selector : ndarray
        Row giving the flap angle [rad] from the system's coordinates.
    bearing : bool, optional
        Thrust bearing fitted (default ``friction.bearing_installed``).
    mu : float, optional
        Friction coefficient (default: the configuration's for the bearing case).

    Returns
    -------
    tuple of CoulombFriction
        One term, or none when the magnitude is zero.
    """
    h_f = flap_friction_magnitude(rotor, omega, bearing, mu) if omega > 0 else 0.0
    return (CoulombFriction(np.asarray(selector, dtype=float), h_f),) if h_f > 0 else ()


def friction_hinge_moment(magnitude: float, delta_dot: ArrayLike) -> Array:
    """Coulomb friction hinge moment on the flap, ``-|h_f| sign(delta')`` [N m].

    At zero rate the moment is 0 here; a stuck flap (static friction) must be handled by the
    solver (the moment then takes any value in [-|h_f|, |h_f|]).
    """
    return -magnitude * np.sign(np.asarray(delta_dot, dtype=float))


def friction_describing_damping(magnitude: float, amplitude: float, frequency: float) -> float:
    """Equivalent viscous hinge damping of Coulomb friction at one harmonic [N m s/rad].

    For ``delta = A sin(w t)`` the first harmonic of ``-|h_f| sign(delta')`` is
    ``-(4 |h_f| / pi) cos(w t)``, equal to ``-c_eq delta'`` with ``c_eq = 4 |h_f| / (pi w A)``.
    A shortcut only: check it against a nonlinear solution (physics-and-methods sec. 6).

    Parameters
    ----------
    magnitude : float
        |h_f| [N m].
    amplitude : float
        Flap amplitude A [rad] (> 0).
    frequency : float
        Circular frequency w [rad/s] (> 0).
    """
    if not (amplitude > 0 and frequency > 0 and math.isfinite(amplitude * frequency)):
        raise InputError("describing function needs amplitude > 0 and frequency > 0")
    return 4.0 * magnitude / (math.pi * frequency * amplitude)
