"""The coupled actuator-flap-rotor system in hover and in vacuum (paper sec. III.D, eq. 32).

Degrees of freedom, after modal reduction (paper: 4 actuator, 4 blade flap, 2 blade torsion
modes)::

    q = [eta_a (actuator modes), eta_b (blade modes)]

with the bender deflection ``q_a = Phi_a eta_a`` (the flap angle ``delta = g . q_a``, eq. 15) and
the blade deflection ``u = Phi_b eta_b`` (flap bending w, elastic twist phi).  First-order states
``x`` carry the indicial unsteady aerodynamics of the flapped section (sec. III.A).

Terms (each switchable to reproduce the paper's studies):

- actuator (eq. 24): bender mass, elastic and centrifugal stiffness (T_CF, eq. 17), flap inertia
  I_delta/d^2 at the tip (eq. 25), propeller hinge stiffness (eq. 26), modal damping zeta, piezo
  forcing from the ac-bias signals S1, S2, Coulomb friction at the hinge (eq. 27);
- aerodynamic hinge moment H(delta, delta', x) (eqs. 1-14) on the actuator;
- blade (eq. 28): elastic flap-torsion FE model with CF and propeller stiffening, structural modal
  damping, quasi-steady aerodynamic stiffness and damping;
- flap lift and moment on the blade, L(q, q') and M(q, q') (eq. 29; ``flap_loads``);
- aerodynamic coupling Delta H(u, u', u''): quasi-steady hinge moment from blade twist, plunge
  and their rates at the flap station (eq. 30; ``coupling`` "aero"/"full");
- inertial coupling Delta I(u''): the flap's static imbalance and the bender's mass accelerated
  by blade flap bending and twist (eq. 31; ``coupling`` "inertial"/"full").  The paper keeps only
  the blade-to-actuator direction (eq. 32 has a zero lower-left block); here the coupling is
  derived from one kinetic energy and therefore enters both ways (symmetric mass matrix).  The
  actuator-to-blade part is small (the flap and bender weigh a few grams).

:func:`assemble` adds one named block per group of the paper's equations, in this order:
:func:`actuator_block` (eqs. 17, 24-26), :func:`blade_block` (eq. 28), :func:`inertial_coupling`
(eq. 31), :func:`flap_aerodynamics` (eqs. 1-14, 29), :func:`aero_coupling` (eq. 30),
:func:`piezo_load` and the hinge friction of :func:`smartrotor.physics.hinge.hinge_friction`
(eq. 27).  Each block returns its matrices; none reads files or knows of the others' storage.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.aero.hover import aero_matrices, hover_aero, steady_hover
from smartrotor.physics.aero.indicial import flap_state_space
from smartrotor.physics.aero.lifting_surface import FlapSpanFactors, flap_span_factors
from smartrotor.physics.aero.quasisteady import dimensional_derivatives, quasisteady_derivatives
from smartrotor.physics.condition import COUPLINGS, ENVIRONMENTS, FLAP_LOADS, Condition, Overrides
from smartrotor.physics.environment import Atmosphere, atmosphere
from smartrotor.physics.hinge import (
    flap_propeller_stiffness,
    hinge_friction,
    hinge_offset_from_feathering_axis,
)
from smartrotor.physics.solve.fet import FetWorkspace
from smartrotor.physics.solve.system import PeriodicSystem, SeparableForcing, state_matrix
from smartrotor.physics.structure import drive
from smartrotor.physics.structure.bender import (
    BenderModel,
    BenderProfile,
    bender_model,
    bender_modes,
    bender_profile,
    depoling_check,
    sheet_arrays,
)
from smartrotor.physics.structure.blade import (
    BladeModel,
    blade_model,
    blade_modes,
    interpolation,
    weighted_rows,
)
from smartrotor.physics.structure.fem import gauss_points, hermite

Array = NDArray[np.float64]

__all__ = [
    "COUPLINGS", "ENVIRONMENTS", "FLAP_LOADS", "ActuatorBlock", "BladeBlock", "Condition",
    "CoupledModel", "FlapAero", "FlapStation", "ModelWorkspace", "Overrides", "actuator_block",
    "actuator_modes", "aero_coupling", "assemble", "blade_block", "flap_aerodynamics",
    "flap_mode", "flap_station", "inertial_coupling", "piezo_load", "stability",
]


# --------------------------------------------------------------------------------------------
# The blocks of eq. (32)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ActuatorBlock:
    """The actuator (bender + flap) in its modal coordinates ``eta_a`` (eqs. 17, 24-26).

    Attributes
    ----------
    bender : BenderModel
        Bender FE model with the flap inertia at the tip and centrifugal stiffening.
    frequencies : ndarray
        Natural frequencies of the modes kept [rad/s].
    shapes : ndarray, shape (n_dof, n_actuator)
        Mass-normalised mode shapes Phi_a.
    r_delta : ndarray, shape (n_actuator,)
        Flap angle per modal coordinate, ``delta = r_delta @ eta_a`` [rad].
    M, C, K : ndarray, shape (n_actuator, n_actuator)
        Modal mass, damping (ratio ``damping.actuator_modal_damping``) and stiffness (elastic,
        centrifugal, propeller hinge stiffness).
    rigid : ndarray, shape (2, n_actuator)
        ``Phi_a^T int m N dx`` and ``Phi_a^T int m x_b N dx`` [kg, kg m]: the bender's inertia
        when the blade section it is clamped in translates and pitches (eq. 31).
    """

    bender: BenderModel
    frequencies: Array
    shapes: Array
    r_delta: Array
    M: Array
    C: Array
    K: Array
    rigid: Array

    @property
    def n(self) -> int:
        """Number of actuator modes."""
        return len(self.frequencies)


def _bender_rigid_coupling(rotor: Rotor, nodes: Array, prof: BenderProfile,
                           npts: int = 6) -> tuple[Array, Array]:
    """``int m N dx`` and ``int m x_b N dx`` over the bender (free DOFs; x_b aft of the EA).

    The bender, clamped chordwise in the blade, moves with the blade section: its absolute
    vertical displacement is ``w - x_b phi + w_bender(x)``, so the kinetic energy couples
    ``w_bender`` to ``w''`` and ``phi''`` through these two vectors.
    """
    x0 = rotor.bender.root_aft_of_elastic_axis
    gx, gw = gauss_points(npts)
    ndof = 2 * len(nodes)
    t1 = np.zeros(ndof)
    t2 = np.zeros(ndof)
    # every element at once: (element, Gauss point) arrays, scattered in element order
    le = np.diff(nodes)[:, None]
    x = nodes[:-1, None] + gx * le
    n, _, _ = hermite(np.broadcast_to(gx, x.shape), le)
    m = prof.mass(x)
    dofs = 2 * np.arange(len(nodes) - 1)[:, None] + np.arange(4)
    np.add.at(t1, dofs, np.einsum("eq,eqi->ei", gw * le * m, n))
    np.add.at(t2, dofs, np.einsum("eq,eqi->ei", gw * le * m * (x0 + x), n))
    return t1[2:], t2[2:]


def actuator_modes(rotor: Rotor, omega: float, profile: BenderProfile | None = None):
    """Bender-flap modes at a rotor speed, without air loads.

    Bender FE with the flap inertia at the tip, centrifugal stiffening (eq. 17) and the propeller
    hinge stiffness (eq. 26).

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s].
    profile : BenderProfile, optional
        The bender's lay-up along its length (default: from the configuration).

    Returns
    -------
    model : BenderModel
        The bender model (its ``stiffness`` without the propeller term).
    stiffness : ndarray
        Stiffness including the propeller hinge stiffness [N/m ...].
    modes : Modes
        The ``analysis.n_actuator_modes`` lowest modes (mass-normalised).
    """
    prof = bender_profile(rotor) if profile is None else profile
    bm = bender_model(rotor, omega, flap_inertia=True, profile=prof)
    g = bm.flap_selector
    k_a = bm.stiffness + flap_propeller_stiffness(rotor, omega) * np.outer(g, g)
    na = min(rotor.analysis.n_actuator_modes, bm.n_dof)
    return bm, k_a, bender_modes(dataclasses.replace(bm, stiffness=k_a), na)


def actuator_block(rotor: Rotor, omega: float, profile: BenderProfile) -> ActuatorBlock:
    """Assemble the actuator equations in modal form (paper eqs. 17, 24-26).

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s].
    profile : BenderProfile
        The bender's lay-up (:func:`smartrotor.physics.structure.bender.bender_profile`).
    """
    bm, k_a, modes = actuator_modes(rotor, omega, profile)
    phi_a = modes.shapes
    zeta_a = rotor.damping.actuator_modal_damping
    t1, t2 = _bender_rigid_coupling(rotor, bm.nodes, profile)
    return ActuatorBlock(
        bender=bm, frequencies=modes.omega, shapes=phi_a, r_delta=bm.flap_selector @ phi_a,
        M=phi_a.T @ bm.mass @ phi_a, C=np.diag(2 * zeta_a * modes.omega),
        K=phi_a.T @ k_a @ phi_a, rigid=np.vstack([phi_a.T @ t1, phi_a.T @ t2]))


@dataclass(frozen=True)
class BladeBlock:
    """The elastic flap-torsion blade in its modal coordinates ``eta_b`` (paper eq. 28).

    Attributes
    ----------
    blade : BladeModel
    frequencies : ndarray
        Rotating natural frequencies [rad/s].
    kinds : tuple of str
        "flap" or "torsion" per mode.
    shapes : ndarray, shape (n_u, n_blade)
        Mode shapes Phi_b on the blade's free DOFs.
    M, C, K : ndarray, shape (n_blade, n_blade)
        Modal mass (structural plus the apparent mass of the sections, if switched on), damping
        (structural ratio ``damping.blade_structural_damping`` plus the quasi-steady aerodynamic
        damping) and stiffness (elastic, centrifugal, propeller and aerodynamic).
    lift_point : (float or None, float or None)
        Drive frequency [rad/s] and inflow ratio of the lift deficiency the aerodynamic terms
        carry (:func:`blade_lift_point`; (None, None): quasi-steady).
    """

    blade: BladeModel
    frequencies: Array
    kinds: tuple[str, ...]
    shapes: Array
    M: Array
    C: Array
    K: Array
    lift_point: tuple[float | None, float | None] = (None, None)

    @property
    def n(self) -> int:
        """Number of blade modes."""
        return self.shapes.shape[1]


def blade_block(rotor: Rotor, omega: float, atm: Atmosphere,
                condition: Condition | None = None) -> BladeBlock:
    """Assemble the blade equations in modal form, with quasi-steady aerodynamics (eq. 28).

    The section aerodynamics follow the switches ``analysis.blade_compressibility`` (Prandtl-
    Glauert lift slope), ``analysis.blade_apparent_mass`` (Theodorsen's noncirculatory loads)
    and ``analysis.blade_lift_deficiency`` (at the drive of ``condition``), see
    :mod:`smartrotor.physics.aero.hover`.

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s]; at 0 or in vacuum the blade has no aerodynamic terms.
    atm : Atmosphere
    condition : Condition, optional
        The point whose drive frequency (and collective, for Loewy's wake spacing) the lift
        deficiency is taken at (:func:`blade_lift_point`); None: quasi-steady.
    """
    an = rotor.analysis
    blade = blade_model(rotor, omega)
    modes = blade_modes(blade, an.n_flap_modes, an.n_torsion_modes)
    phi_b = modes.shapes
    M = phi_b.T @ blade.M @ phi_b
    K = phi_b.T @ blade.K @ phi_b
    C = np.diag(2 * rotor.damping.blade_structural_damping * modes.frequencies)
    lift_point: tuple[float | None, float | None] = (None, None)
    if not _still_air(omega, atm):
        if condition is not None:
            lift_point = blade_lift_point(rotor, condition, blade, atm)
        am = aero_matrices(blade, hover_aero(rotor), atm, frequency=lift_point[0],
                           inflow=lift_point[1])
        K = K + phi_b.T @ am.A_K @ phi_b
        C = C + phi_b.T @ am.A_C @ phi_b
        M = M + phi_b.T @ am.A_M @ phi_b
    return BladeBlock(blade=blade, frequencies=modes.frequencies, kinds=tuple(modes.kinds),
                      shapes=phi_b, M=M, C=C, K=K, lift_point=lift_point)


@dataclass(frozen=True)
class FlapStation:
    """Blade kinematics at the flap's mid-span, on the blade's modal coordinates.

    Attributes
    ----------
    w, phi, dw : ndarray, shape (n_blade,)
        Flap bending w [m], elastic twist phi [rad] and slope w' [-] per modal coordinate.
    load_rows : ndarray, shape (2, n_u)
        Virtual-work rows of the flap lift (at the quarter chord) and moment on the blade DOFs:
        at the flap station in strip theory, spread over the blade by the lattice's spanwise
        distributions with ``analysis.flap_span_loads = lifting-surface``.
    """

    w: Array
    phi: Array
    dw: Array
    load_rows: Array


def flap_station(rotor: Rotor, blade: BladeBlock) -> FlapStation:
    """Interpolate the blade's mode shapes at the flap station (``rotor.flap_radius``).

    The flap's lift and moment act on the blade where :func:`flap_span_loads` puts them: at the
    station (strip theory) or spread over the lattice's strips, each strip's share at its
    quarter chord.

    Parameters
    ----------
    rotor : Rotor
    blade : BladeBlock
    """
    ip = interpolation(blade.blade, rotor.flap_radius)
    phi_b = blade.shapes
    x_qc = 0.25 * rotor.rotor.chord - rotor.blade.elastic_axis_from_leading_edge
    spread = flap_span_loads(rotor)
    lift, moment = weighted_rows(blade.blade, spread.radii,
                                 [spread.lift_distribution, spread.moment_distribution])
    lift_row = lift[0] - x_qc * lift[2]
    moment_row = moment[2]
    return FlapStation(w=ip.w @ phi_b, phi=ip.phi @ phi_b, dw=ip.dw @ phi_b,
                       load_rows=np.vstack([lift_row, moment_row]))


def inertial_coupling(rotor: Rotor, omega: float, act: ActuatorBlock,
                      station: FlapStation) -> tuple[Array, Array]:
    """Inertial coupling of actuator and blade, Delta I (paper eq. 31).

    A flap element xi aft of the hinge moves by ``z = w - (x_h + xi) phi - xi delta``, so the
    delta equation gets ``-S w'' + (S x_h + I_delta) phi''``; the bender, clamped in the blade,
    moves with the section.  The same kinetic energy in the rotating frame has a centrifugal
    potential ``-1/2 Omega^2 (r^2 + y^2)``: (a) a mass displaced vertically by z on a blade of
    slope w' moves inboard by ``z w'`` (like the blade's ``-Omega^2 m x_I r w' phi``); (b) pitch
    and flap rotations shorten the chordwise distance (the propeller terms).

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s].
    act : ActuatorBlock
    station : FlapStation

    Returns
    -------
    mass, stiffness : ndarray, shape (n_actuator, n_blade)
        Upper-right blocks; the lower-left blocks are their transposes (one kinetic energy).
    """
    f = rotor.flap
    s_flap = f.mass * f.cg_aft_of_hinge
    x_h = hinge_offset_from_feathering_axis(rotor)
    j_flap = s_flap * x_h + f.inertia_about_hinge              # int (x_h + xi) xi dm
    a1, a2 = act.rigid
    r_delta, w_row, p_row, dw_row = act.r_delta, station.w, station.phi, station.dw
    mass = (np.outer(r_delta, -s_flap * w_row + j_flap * p_row)
            + np.outer(a1, w_row) - np.outer(a2, p_row))
    stiffness = omega**2 * (rotor.flap_radius * (np.outer(a1, dw_row)
                                                 - s_flap * np.outer(r_delta, dw_row))
                            + j_flap * np.outer(r_delta, p_row) - np.outer(a2, p_row))
    return mass, stiffness


@dataclass(frozen=True)
class FlapAero:
    """Unsteady flap aerodynamics of the section at the flap station (eqs. 1-14, 29).

    States ``x' = A x + Bq q + Bv q'`` (the indicial lags), loads on the DOFs ``G x`` plus
    the direct feedthrough of ``(delta, delta', delta'')``, which :func:`assemble` moves to the
    left-hand side as ``K -= dK``, ``C -= dC``, ``M -= dM``.

    Attributes
    ----------
    A, Bq, Bv, G : ndarray
        State matrices (m, m), (m, n), (m, n), (n, m).
    dK, dC, dM : ndarray, shape (n, n)
        Direct-feedthrough stiffness, damping and mass (subtracted from the structure's).
    outputs : tuple of ndarray
        ``(C, D)`` output matrices: rows lift [N], moment about the quarter chord [N m], hinge
        moment [N m] (whole flap span) from ``x`` and ``(delta, delta', delta'')``.
    mach : float
        Mach number of the flap section [-].
    velocity : float
        Section speed at the flap station [m/s].
    """

    A: Array
    Bq: Array
    Bv: Array
    G: Array
    dK: Array
    dC: Array
    dM: Array
    outputs: tuple[Array, Array]
    mach: float
    velocity: float


def flap_aerodynamics(rotor: Rotor, omega: float, atm: Atmosphere, flap_loads: str,
                      act: ActuatorBlock, blade: BladeBlock,
                      station: FlapStation) -> FlapAero:
    """Indicial flap aerodynamics: hinge moment on the actuator, lift and moment on the blade.

    The section model of :func:`smartrotor.physics.aero.indicial.flap_state_space` with the
    constants ``analysis.flap_indicial``, its three loads scaled by the flap-load effectiveness
    ``flap.load_effectiveness`` (two-dimensional section data) and, with
    ``analysis.flap_span_loads = lifting-surface``, by the finite-span factors of
    :func:`flap_span_loads` (the flap's lift spread over the blade and partly lost at the tip, its
    hinge moment reduced by the downwash of its edge vortices).

    Parameters
    ----------
    rotor : Rotor
    omega : float
        Rotor speed [rad/s] (> 0, in air).
    atm : Atmosphere
    flap_loads : {"full", "lift", "moment"}
        Flap loads on the blade (paper Fig. 11: a hypothetical pure-lift / pure-moment flap).
    act, blade, station
        The actuator and blade blocks and the flap-station kinematics.
    """
    na, nb = act.n, blade.n
    n = na + nb
    ia, ib = slice(0, na), slice(na, n)
    v_f = omega * rotor.flap_radius
    mach = v_f / atm.speed_of_sound
    ss = flap_state_space(mach, v_f, rotor.rotor.chord, rotor.flap.chord_ratio,
                          rotor.analysis.flap_indicial, density=atm.density)
    # measured / thin-airfoil flap loads (gap, boundary layer), lift, moment and hinge together,
    # times the finite-span / strip ratios of the flap's lift, moment and hinge moment
    span_factors = flap_span_loads(rotor)
    ss = ss.scaled_outputs(rotor.flap.load_effectiveness
                           * np.array([span_factors.lift, span_factors.moment,
                                       span_factors.hinge]))
    span = rotor.flap.span
    c_out = span * ss.C                                      # rows: lift, moment c/4, hinge
    d_out = span * ss.D
    if flap_loads == "lift":
        c_out[1] = 0.0
        d_out[1] = 0.0
    elif flap_loads == "moment":
        c_out[0] = 0.0
        d_out[0] = 0.0
    delta_full = np.concatenate([act.r_delta, np.zeros(nb)])
    if np.any(ss.B[:, 2]):
        raise InputError("flap model with a delta'' input is not supported by the solver")
    # generalised-force rows of the three outputs on q
    out_rows = np.zeros((3, n))
    out_rows[0, ib] = station.load_rows[0] @ blade.shapes
    out_rows[1, ib] = station.load_rows[1] @ blade.shapes
    out_rows[2, ia] = act.r_delta
    dd = out_rows.T @ d_out                                  # (n, 3)
    return FlapAero(A=ss.A, Bq=np.outer(ss.B[:, 0], delta_full),
                    Bv=np.outer(ss.B[:, 1], delta_full), G=out_rows.T @ c_out,
                    dK=np.outer(dd[:, 0], delta_full), dC=np.outer(dd[:, 1], delta_full),
                    dM=np.outer(dd[:, 2], delta_full), outputs=(c_out, d_out), mach=mach,
                    velocity=v_f)


def flap_span_loads(rotor: Rotor) -> FlapSpanFactors:
    """Finite-span / strip ratios of the flap's lift, moment and hinge moment (steady).

    ``analysis.flap_span_loads = lifting-surface``: the vortex lattice of the blade from the root
    cut-out to the tip (:func:`~smartrotor.physics.aero.lifting_surface.flap_span_factors`;
    cached per geometry), with the spanwise distribution of the flap-induced lift and moment;
    ``strip``: all three 1, the loads at the flap station (two-dimensional strip theory, the
    paper's analysis).

    Parameters
    ----------
    rotor : Rotor
    """
    if rotor.analysis.flap_span_loads == "strip":
        return FlapSpanFactors(1.0, 1.0, 1.0, rotor.flap.radial_position_fraction,
                               (rotor.flap_radius,), (1.0,), (1.0,))
    return flap_span_factors(rotor.rotor.radius, rotor.rotor.root_cutout, rotor.rotor.chord,
                             rotor.flap.span, rotor.flap_radius, rotor.flap.chord_ratio)


def aero_coupling(rotor: Rotor, atm: Atmosphere, aero: FlapAero, act: ActuatorBlock,
                  station: FlapStation) -> tuple[Array, Array, Array]:
    """Aerodynamic coupling Delta H: quasi-steady hinge moment of blade motion (paper eq. 30).

    Blade twist, plunge and their rates at the flap station give a hinge moment; motions:
    ``alpha = phi``, ``h_plunge = -w`` (Theodorsen's plunge is positive down).  Scaled by the
    flap-load effectiveness like the flap's own hinge moment.

    Parameters
    ----------
    rotor : Rotor
    atm : Atmosphere
    aero : FlapAero
        The flap section's aerodynamics (Mach number, speed).
    act : ActuatorBlock
    station : FlapStation

    Returns
    -------
    stiffness, damping, mass : ndarray, shape (n_actuator, n_blade)
        Blocks subtracted from the actuator rows (the moment is a load on the right-hand side).
    """
    chord = rotor.rotor.chord
    x_ea = rotor.blade.elastic_axis_from_leading_edge
    a_axis = (x_ea - 0.5 * chord) / (0.5 * chord)
    qs = quasisteady_derivatives(rotor.flap.chord_ratio, a_axis, aero.mach)
    h = (rotor.flap.load_effectiveness * rotor.flap.span
         * dimensional_derivatives(qs, atm.density, aero.velocity, chord)[2])
    w_row, p_row = station.w, station.phi
    k_row = h[0] * p_row
    c_row = -h[1] * w_row + h[2] * p_row
    m_row = -h[3] * w_row + h[4] * p_row
    return (np.outer(act.r_delta, k_row), np.outer(act.r_delta, c_row),
            np.outer(act.r_delta, m_row))


def piezo_load(act: ActuatorBlock, n: int) -> Array:
    """Generalised load per volt of the drive signals S1 and S2, shape (2, n) [N/V ...].

    Parameters
    ----------
    act : ActuatorBlock
    n : int
        Number of DOFs of the coupled system (actuator modes first).
    """
    load = np.zeros((2, n))
    load[:, :act.n] = act.bender.piezo_load @ act.shapes
    return load


# --------------------------------------------------------------------------------------------
# The assembled model
# --------------------------------------------------------------------------------------------

@dataclass
class ModelWorkspace:
    """What is derived from a model's matrices alone, kept between solves.

    Shared by the copies :meth:`CoupledModel.with_drive` and :meth:`CoupledModel.with_friction`
    make (they change the forcing and the friction magnitude, not the matrices).

    Attributes
    ----------
    fet : FetWorkspace
        Factorised FET operators and friction influence matrices per (period, mesh).
    stability : tuple of float or None
        ``(growth rate [1/s], frequency [Hz])`` of the least stable mode (:func:`stability`).
    trim_rows : tuple or None
        ``(HoverTrim or None, LoadRows)``: steady hover and the hub-load rows
        (:func:`smartrotor.physics.model.hover_trim_and_rows`).
    tip_twist_row : ndarray or None
        Elastic twist at the blade tip per blade modal coordinate [rad].
    stall_note : str or None
        Why the steady trim lies beyond the blade model's lift range ("" if it does not;
        :func:`smartrotor.physics.model.stall_note`).
    bender_sheets : tuple or None
        The bender's sheets for the depoling check of every drive
        (:func:`smartrotor.physics.structure.bender.sheet_arrays`).
    """

    fet: FetWorkspace = dataclasses.field(default_factory=FetWorkspace)
    stability: tuple[float, float] | None = None
    trim_rows: tuple | None = None
    tip_twist_row: Array | None = None
    stall_note: str | None = None
    bender_sheets: tuple | None = None


@dataclass(frozen=True)
class CoupledModel:
    """The assembled coupled system and what is needed to recover physical outputs.

    Attributes
    ----------
    rotor : Rotor
        Configuration (overrides applied).
    condition : Condition
    system : PeriodicSystem
        Equations in modal coordinates ``q = [eta_a, eta_b]`` and aerodynamic states ``x``.
    n_actuator, n_blade : int
        Number of actuator and blade modes.
    delta_row : ndarray, shape (n,)
        Flap angle ``delta = delta_row @ q`` [rad].
    blade_shapes : ndarray, shape (n_u, n_blade)
        Blade mode shapes on the blade's free DOFs.
    blade : BladeModel
    flap_aero : tuple of ndarray or None
        ``(C, D)`` output matrices of the flap section model: rows lift [N], moment about the
        quarter chord [N m], hinge moment [N m] (whole flap span) from ``x`` and
        ``(delta, delta', delta'')``; None in still air.
    flap_rows : ndarray, shape (2, n_u)
        Virtual-work rows of the flap lift (at the quarter chord) and moment on the blade DOFs.
    atmosphere : Atmosphere
    friction_magnitude : float
        Coulomb hinge-moment magnitude [N m].
    actuator_hz : ndarray
        Natural frequencies of the actuator modes used (rotating, with flap inertia) [Hz].
    blade_per_rev : ndarray
        Blade modal frequencies / rotor speed (NaN at 0 rpm).
    blade_kinds : tuple of str
        "flap" or "torsion" for each blade mode.
    actuator_translation : ndarray, shape (n_actuator,)
        ``Phi_a^T int m N dx``: the bender's inertial force per unit modal acceleration [kg].
    piezo_load : ndarray, shape (2, n)
        Generalised load per volt of the drive signals S1 and S2 [N/V ...].
    workspace : ModelWorkspace
        Operators derived from the matrices alone (see :class:`ModelWorkspace`).
    """

    rotor: Rotor
    condition: Condition
    system: PeriodicSystem
    n_actuator: int
    n_blade: int
    delta_row: Array
    blade_shapes: Array
    blade: BladeModel
    flap_aero: tuple[Array, Array] | None
    flap_rows: Array
    atmosphere: Atmosphere
    friction_magnitude: float
    actuator_hz: Array
    blade_per_rev: Array
    blade_kinds: tuple[str, ...]
    actuator_translation: Array
    piezo_load: Array
    workspace: ModelWorkspace = dataclasses.field(default_factory=ModelWorkspace, compare=False,
                                                  repr=False)
    #: drive frequency [rad/s] and inflow ratio of the blade's lift deficiency
    #: (:func:`blade_lift_point`; (None, None): quasi-steady blade loads)
    blade_lift_point: tuple[float | None, float | None] = (None, None)

    def with_drive(self, condition: Condition) -> CoupledModel:
        """Return the same assembled system driven at another frequency, voltage or ac bias.

        Only the forcing and the period depend on the drive, so a sweep over excitation
        frequency or voltage at one rotor speed reuses every matrix.  ``condition`` must have
        this model's :meth:`Condition.structure_key`.

        Raises
        ------
        InputError
            If the drive would depole the bender, or the condition changes the structure.
        """
        if condition.structure_key() != self.condition.structure_key():
            raise InputError("with_drive changes only the drive; assemble a new model for "
                             "another rotor speed, collective, environment or switch")
        if model_key(self.rotor, condition) != model_key(self.rotor, self.condition):
            raise InputError("with_drive: the blade's lift deficiency is taken at the drive "
                             "frequency; assemble a new model for another frequency")
        ws = self.workspace
        if ws.bender_sheets is None:
            ws.bender_sheets = sheet_arrays(self.rotor)
        drive.check_depoling(condition.voltage_rms, condition.ac_bias, *ws.bender_sheets)
        load = self.piezo_load
        f, v, n_bias = condition.excitation_hz, condition.voltage_rms, condition.ac_bias

        def signals(t: Array) -> Array:
            # the sheet voltages of unit peak input (linear in the amplitude sqrt(2) v)
            return np.column_stack(drive.ac_bias_signals(t, _UNIT_RMS, n_bias, f))

        forcing = SeparableForcing(signals, load, ("ac-bias", float(n_bias), float(f)),
                                   amplitude=math.sqrt(2.0) * v)
        system = dataclasses.replace(self.system, forcing=forcing, period=1.0 / f)
        return dataclasses.replace(self, system=system, condition=condition)

    def with_friction(self, mu: float | None = None) -> CoupledModel:
        """Return the same model with the hinge friction coefficient ``mu`` [-] (paper eq. 27).

        The one way to change friction: the magnitude follows from the hinge's law
        (:func:`smartrotor.physics.hinge.hinge_friction`) at this rotor speed and bearing;
        the matrices and the workspace are shared with this model.  ``None`` gives the
        configuration's coefficient.
        """
        rotor = Overrides(mu=mu).apply(self.rotor)
        friction = hinge_friction(rotor, self.condition.omega, self.delta_row,
                                  self.condition.bearing)
        system = dataclasses.replace(self.system, friction=friction)
        return dataclasses.replace(self, rotor=rotor, system=system,
                                   friction_magnitude=friction[0].magnitude if friction else 0.0)


def model_key(rotor: Rotor, condition: Condition) -> tuple:
    """Return what the model of ``rotor`` assembled at ``condition`` depends on.

    The condition's :meth:`~smartrotor.physics.condition.Condition.structure_key`, and the drive
    frequency too when ``analysis.blade_lift_deficiency`` is on and the blade has aerodynamic
    loads (the deficiency is taken at the drive, :func:`blade_lift_point`): points with equal
    keys share one assembled model (:meth:`CoupledModel.with_drive`).
    """
    key = condition.structure_key()
    if rotor.analysis.blade_lift_deficiency != "quasi-steady" and not _still_air(
            condition.omega, atmosphere(condition.environment, condition.pressure)):
        key += (condition.excitation_hz,)
    return key


def blade_lift_point(rotor: Rotor, condition: Condition, blade: BladeModel,
                     atm: Atmosphere) -> tuple[float | None, float | None]:
    """Drive frequency [rad/s] and inflow ratio at which the blade's lift deficiency is taken.

    ``(None, None)`` with ``analysis.blade_lift_deficiency = quasi-steady`` (the blade loads do
    not depend on the drive); otherwise the drive's frequency ``2 pi f``, and for ``loewy`` the
    mean inflow ratio of the steady hover trim of ``blade`` (the rotor's blade model at the
    condition's speed) at the condition's collective in ``atm`` (the spacing of the returning
    wake's layers).
    """
    kind = rotor.analysis.blade_lift_deficiency
    if kind == "quasi-steady":
        return None, None
    frequency = 2.0 * math.pi * condition.excitation_hz
    if kind != "loewy":
        return frequency, None
    trim = steady_hover(blade, hover_aero(rotor), condition.collective, atm)
    return frequency, trim.inflow_ratio


def _still_air(omega: float, atm: Atmosphere) -> bool:
    return omega <= 0 or atm.density <= 0


def assemble(rotor: Rotor | str, condition: Condition) -> CoupledModel:
    """Assemble the coupled system of paper eq. (32) for one condition.

    Parameters
    ----------
    rotor : Rotor or str
        Configuration (overrides already applied, see :meth:`Overrides.apply`).
    condition : Condition
        Test point.

    Returns
    -------
    CoupledModel
    """
    rotor = load_rotor(rotor)
    cond = condition
    omega = cond.omega
    atm = atmosphere(cond.environment, cond.pressure)
    prof = bender_profile(rotor)
    _check_drive(rotor, cond)

    act = actuator_block(rotor, omega, prof)
    blade = blade_block(rotor, omega, atm, cond)
    na, nb = act.n, blade.n
    n = na + nb
    ia, ib = slice(0, na), slice(na, n)
    M = np.zeros((n, n))
    C = np.zeros((n, n))
    K = np.zeros((n, n))
    M[ia, ia], C[ia, ia], K[ia, ia] = act.M, act.C, act.K
    M[ib, ib], C[ib, ib], K[ib, ib] = blade.M, blade.C, blade.K
    station = flap_station(rotor, blade)

    if cond.coupling in ("full", "inertial"):
        m_ab, k_ab = inertial_coupling(rotor, omega, act, station)
        M[ia, ib] += m_ab
        M[ib, ia] += m_ab.T
        K[ia, ib] += k_ab
        K[ib, ia] += k_ab.T

    aero = None
    A = np.zeros((0, 0))
    Bq = Bv = G = None
    if not _still_air(omega, atm):
        aero = flap_aerodynamics(rotor, omega, atm, cond.flap_loads, act, blade, station)
        A, Bq, Bv, G = aero.A, aero.Bq, aero.Bv, aero.G
        K -= aero.dK
        C -= aero.dC
        M -= aero.dM
        if cond.coupling in ("full", "aero"):
            k_h, c_h, m_h = aero_coupling(rotor, atm, aero, act, station)
            K[ia, ib] -= k_h
            C[ia, ib] -= c_h
            M[ia, ib] -= m_h

    delta_row = np.concatenate([act.r_delta, np.zeros(nb)])
    friction = hinge_friction(rotor, omega, delta_row, cond.bearing)
    system = PeriodicSystem(M, C, K, _zero_forcing(n), 1.0, A=A, Bq=Bq, Bv=Bv, G=G,
                            friction=friction)
    per_rev = blade.frequencies / omega if omega > 0 else np.full(nb, np.nan)
    model = CoupledModel(rotor=rotor, condition=cond, system=system, n_actuator=na, n_blade=nb,
                         delta_row=delta_row, blade_shapes=blade.shapes, blade=blade.blade,
                         flap_aero=aero.outputs if aero is not None else None,
                         flap_rows=station.load_rows, atmosphere=atm,
                         friction_magnitude=friction[0].magnitude if friction else 0.0,
                         actuator_hz=act.frequencies / (2 * math.pi),
                         blade_per_rev=per_rev, blade_kinds=blade.kinds,
                         actuator_translation=act.rigid[0], piezo_load=piezo_load(act, n),
                         blade_lift_point=blade.lift_point)
    return model.with_drive(cond)


def stability(system: PeriodicSystem) -> tuple[float, float]:
    """Eigen-analysis of the linear coupled system (friction left out).

    Parameters
    ----------
    system : PeriodicSystem

    Returns
    -------
    growth : float
        Largest real part of the eigenvalues [1/s]; > 0 means the system is unstable (flutter):
        no periodic response would be observed and the time-marching reference diverges.
    frequency_hz : float
        Damped frequency of that mode [Hz].
    """
    ev = np.linalg.eigvals(state_matrix(system))
    i = int(np.argmax(ev.real))
    return float(ev[i].real), float(abs(ev[i].imag) / (2 * math.pi))


def flap_mode(model: CoupledModel, a: Array | None = None) -> tuple[complex, Array]:
    """Return the bender–flap mode of a model: the eigenvalue that dominates the flap response.

    Among the oscillatory eigenvalues of the linear system (friction left out), the one whose
    residue from the piezo drive to the flap angle over its magnitude, ``|(c_δ v_j)(w_j b)| /
    |λ_j|`` (right and left eigenvectors v, w: the mode's share of the flap's static response),
    is largest: the mode a resonant drive excites and a ring-down shows.  In
    hover the blade and aerodynamic modes crowd the actuator's frequency, so nearness to the
    actuator's natural frequency alone can pick a blade mode.

    Parameters
    ----------
    model : CoupledModel
    a : ndarray, optional
        Its first-order state matrix (:func:`~smartrotor.physics.solve.system.state_matrix`).

    Returns
    -------
    lam : complex
        The eigenvalue [1/s] (positive imaginary part).
    eigenvalues : ndarray
        All eigenvalues of the system [1/s].
    """
    system = model.system
    a = state_matrix(system) if a is None else a
    n = system.n
    ev, right = np.linalg.eig(a)
    left = np.linalg.inv(right)
    b = np.zeros(a.shape[0])
    b[n:2 * n] = np.linalg.solve(system.M, model.piezo_load[0] + model.piezo_load[1])
    c = np.zeros(a.shape[0])
    c[:n] = model.delta_row
    residue = np.abs((c @ right) * (left @ b)) / np.abs(ev)
    osc = np.flatnonzero(ev.imag > 1e-6)
    j = osc[int(np.argmax(residue[osc]))]
    return complex(ev[j]), ev


#: rms of a sine of unit peak: the ac-bias signals of unit amplitude
_UNIT_RMS = 1.0 / math.sqrt(2.0)


def _zero_forcing(n: int):
    return lambda t: np.zeros((len(t), n))


def _check_drive(rotor: Rotor, cond: Condition) -> None:
    depoling_check(rotor, cond.voltage_rms, cond.ac_bias)
