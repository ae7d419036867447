"""Piezo bender: laminate section, finite-element beam and bench (0-rpm) response.

Model (paper sec. III.B, eqs. 15-24): a Bernoulli-Euler cantilever of length L clamped at its
forward end, its section a laminate of PZT sheets on both sides of a shim.  The bender lies
chordwise in the blade; x runs from the clamp (x = 0) to the tip (x = L).

Conventions
-----------
- z is measured from the shim mid-plane towards the *top* layers; the transverse displacement w is
  positive towards the top layers too, so the bending strain is ``eps = -z w''`` (the paper's eq. 18
  writes ``eps = z w''``, i.e. measures w the other way; only the sign of the piezo load changes).
- A layer's induced strain is ``Lambda = side * d31 * V / t`` with ``side = +1`` on top and ``-1``
  on the bottom: a positive voltage drives a top sheet along its polarization and a bottom sheet
  against it (the "equal but opposite fields" of sec. II).  With d31 < 0 a positive voltage
  contracts the top and stretches the bottom, so w_tip > 0.
- The linkage (eq. 15) is taken as the definition of the sense of w: ``delta = w_tip / d`` with the
  flap deflection delta positive trailing edge down, and a hinge moment h acting on the flap
  (positive in the sense of delta) loads the bender tip with ``F = h / d`` in the sense of w.
- The *actuation moment* ``M_a = -(M_Lambda - (B/A) N_Lambda)`` is the applied bending moment
  equivalent to the induced strains about the neutral axis: the free curvature is
  ``w'' = M_a / EI`` and the consistent load is ``int M_a N'' dx`` (eq. 21, the ``-int M_Lambda
  w''`` term).

References
----------
Koratkar & Chopra (2000), sec. III.B; Smits, Dalke & Cooney, "The constituent equations of
piezoelectric bimorphs", Sensors and Actuators A 28, 1991 (bimorph limits); Chopra, "Review of
state of art of smart structures and integrated systems", AIAA J. 40(11), 2002 (laminate
bender model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.structure import drive
from smartrotor.physics.structure.fem import gauss_points, hermite

Array = NDArray[np.float64]

_SIDE = {"top": 1, "bottom": -1}
_SIGNAL = {"s1": 0, "s2": 1}


# --------------------------------------------------------------------------------------------
# Laminate section
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class LaminateSection:
    """Section properties of a laminate per unit width (multiply by the width).

    Attributes
    ----------
    bending_stiffness : float
        EI_TOT / width about the neutral axis [N m] (``D - B^2/A``).
    mass : float
        Mass per length / width [kg/m^2].
    actuation_moment : ndarray, shape (2,)
        Actuation moment M_a / width per volt of S1 and of S2 [N/V].
    neutral_axis : float
        Neutral-axis height above the shim mid-plane [m] (0 for a symmetric stack).
    thickness : float
        Total thickness [m].
    """

    bending_stiffness: float
    mass: float
    actuation_moment: Array
    neutral_axis: float
    thickness: float


def laminate_section(shim_thickness: float, shim_modulus: float, shim_density: float,
                     thickness: ArrayLike, modulus: ArrayLike, density: ArrayLike,
                     d31: ArrayLike, side: ArrayLike, signal: ArrayLike,
                     present: ArrayLike | None = None, bond_thickness: float = 0.0,
                     bond_modulus: float = 0.0, bond_density: float = 0.0) -> LaminateSection:
    """Bending stiffness, mass and actuation moment of a piezo laminate, per unit width.

    ``EI_TOT = sum_k E_k (z_top^3 - z_bot^3)/3`` and
    ``M_Lambda = sum_PZT E_k Lambda_k (z_top^2 - z_bot^2)/2`` about the shim mid-plane (paper,
    definitions after eq. 21), corrected to the neutral axis when the stack is not symmetric.

    Parameters
    ----------
    shim_thickness : float
        Shim thickness [m] (0 for a shimless bimorph).
    shim_modulus, shim_density : float
        Shim Young's modulus [Pa] and density [kg/m^3].
    thickness, modulus, density, d31 : array_like, shape (n,)
        Piezo layers, each side listed from the shim outward: thickness [m], Young's modulus
        [Pa], density [kg/m^3], piezoelectric coefficient [m/V].
    side : array_like of {+1, -1}, shape (n,)
        +1 for a top layer, -1 for a bottom layer.
    signal : array_like of {0, 1}, shape (n,)
        Drive signal of each layer: 0 = S1, 1 = S2.
    present : array_like of bool, shape (n,), optional
        Which layers exist at this station (stepped taper); absent layers are skipped and the
        layers outside them move inward.
    bond_thickness, bond_modulus, bond_density : float
        Adhesive film beneath each present piezo layer [m, Pa, kg/m^3] (default none).

    Returns
    -------
    LaminateSection
    """
    t = np.asarray(thickness, dtype=float)
    e = np.asarray(modulus, dtype=float) * np.ones_like(t)
    rho = np.asarray(density, dtype=float) * np.ones_like(t)
    d = np.asarray(d31, dtype=float) * np.ones_like(t)
    sd = np.asarray(side, dtype=int)
    sg = np.asarray(signal, dtype=int)
    here = np.ones(t.shape, dtype=bool) if present is None else np.asarray(present, dtype=bool)
    if np.any(t <= 0) or shim_thickness < 0 or bond_thickness < 0:
        raise InputError("laminate: layer thicknesses must be > 0 (shim and bond >= 0)")
    half = 0.5 * shim_thickness
    # sub-layers (z_bot, z_top, E, rho); piezo ones also (Lambda per volt, signal index)
    lam: list[tuple[float, float, float, float]] = []
    act: list[tuple[float, float, float, float, int]] = []
    if shim_thickness > 0:
        lam.append((-half, half, shim_modulus, shim_density))
    for s in (1, -1):
        z = half  # distance from the mid-plane of the next free surface on this side
        for k in np.nonzero(here & (sd == s))[0]:
            if bond_thickness > 0:
                lo, hi = z, z + bond_thickness
                lam.append((lo, hi, bond_modulus, bond_density) if s > 0
                           else (-hi, -lo, bond_modulus, bond_density))
                z = hi
            lo, hi = z, z + t[k]
            zb, zt = (lo, hi) if s > 0 else (-hi, -lo)
            lam.append((zb, zt, e[k], rho[k]))
            act.append((zb, zt, e[k], s * d[k] / t[k], int(sg[k])))
            z = hi
    if not lam:
        raise InputError("laminate: no layer present")
    zb = np.array([p[0] for p in lam])
    zt = np.array([p[1] for p in lam])
    ee = np.array([p[2] for p in lam])
    rr = np.array([p[3] for p in lam])
    a_ = float(np.sum(ee * (zt - zb)))
    b_ = float(np.sum(ee * (zt**2 - zb**2)) / 2.0)
    d_ = float(np.sum(ee * (zt**3 - zb**3)) / 3.0)
    mass = float(np.sum(rr * (zt - zb)))
    n_lam = np.zeros(2)
    m_lam = np.zeros(2)
    for lo, hi, ek, lam_per_volt, j in act:
        n_lam[j] += ek * lam_per_volt * (hi - lo)
        m_lam[j] += ek * lam_per_volt * (hi**2 - lo**2) / 2.0
    ei = d_ - b_**2 / a_
    m_a = -(m_lam - (b_ / a_) * n_lam)
    return LaminateSection(bending_stiffness=ei, mass=mass, actuation_moment=m_a,
                           neutral_axis=b_ / a_, thickness=float(zt.max() - zb.min()))



# --------------------------------------------------------------------------------------------
# Properties along the bender (stepped layers, linear width taper)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BenderProfile:
    """Section properties along a bender: piecewise-constant stack times a linear width.

    Attributes
    ----------
    length : float
        Free length L [m].
    width_root, width_tip : float
        Width at the clamp and at the tip [m] (linear in between).
    breaks : ndarray, shape (n_seg + 1,)
        Ends of the segments of constant layer stack, from 0 to L [m].
    sections : tuple of LaminateSection
        Per-width section of each segment.
    layer_thickness, layer_side, layer_signal, layer_depoling_field : ndarray
        Per piezo layer: thickness [m], side (+1 top/-1 bottom), signal (0 = S1, 1 = S2),
        depoling field of its material [V/m].
    """

    length: float
    width_root: float
    width_tip: float
    breaks: Array
    sections: tuple[LaminateSection, ...]
    layer_thickness: Array
    layer_side: Array
    layer_signal: Array
    layer_depoling_field: Array

    def width(self, x: ArrayLike) -> Array:
        """Width at x [m]."""
        xa = np.asarray(x, dtype=float)
        return self.width_root + (self.width_tip - self.width_root) * xa / self.length

    def _segment(self, x: ArrayLike) -> Array:
        idx = np.searchsorted(self.breaks, np.asarray(x, dtype=float), side="right") - 1
        return np.clip(idx, 0, len(self.sections) - 1)

    @cached_property
    def _per_width(self) -> Array:
        """Per-width EI, m, M_a(S1), M_a(S2) of each segment, shape (4, n_seg)."""
        return np.array([[s.bending_stiffness, s.mass, *s.actuation_moment]
                         for s in self.sections]).T

    def stiffness(self, x: ArrayLike) -> Array:
        """Bending stiffness EI_TOT(x) [N m^2]."""
        return self._per_width[0][self._segment(x)] * self.width(x)

    def mass(self, x: ArrayLike) -> Array:
        """Mass per unit length m(x) [kg/m]."""
        return self._per_width[1][self._segment(x)] * self.width(x)

    def actuation_moment(self, x: ArrayLike, signal: int) -> Array:
        """Actuation moment M_a(x) per volt of S1 (``signal=0``) or S2 (``signal=1``) [N m/V]."""
        return self._per_width[2 + signal][self._segment(x)] * self.width(x)

    def tension(self, x: ArrayLike, omega: float, root_offset: float) -> Array:
        """Centrifugal tension T_CF(x) of the bender (paper eq. 17) [N].

        ``T(x) = Omega^2 int_x^L m(s) (x0 + s) ds`` where ``x0`` is the chordwise distance of
        the clamp aft of the plane through the rotation axis and the feathering axis (the
        chordwise component of the centrifugal acceleration of a point is ``Omega^2`` times its
        chordwise distance from that plane).  The integrand is quadratic on each segment and is
        integrated exactly (2-point Gauss).  For a uniform bender
        ``T = m Omega^2 [x0 (L - x) + (L^2 - x^2)/2]``: the paper's closed form for ``x0 = 0``.

        Parameters
        ----------
        x : array_like
            Stations from the clamp [m].
        omega : float
            Rotor speed [rad/s].
        root_offset : float
            Chordwise distance x0 of the clamp aft of the feathering axis [m].
        """
        xa = np.asarray(x, dtype=float)
        gp, gw = gauss_points(2)

        def integral(lo: Array, hi: Array) -> Array:
            lo, hi = np.broadcast_arrays(np.asarray(lo, float), np.asarray(hi, float))
            s = lo[..., None] + (hi - lo)[..., None] * gp
            return np.sum(gw * self.mass(s) * (root_offset + s), axis=-1) * (hi - lo)

        seg_int = integral(self.breaks[:-1], self.breaks[1:])
        # integral from the end of each segment to L
        tail = np.concatenate([np.cumsum(seg_int[::-1])[::-1][1:], [0.0]])
        idx = self._segment(xa)
        return omega**2 * (integral(xa, self.breaks[idx + 1]) + tail[idx])


def bender_profile(rotor: Rotor, bond_thickness: float = 0.0, bond_modulus: float = 0.0,
                   bond_density: float = 0.0) -> BenderProfile:
    """Build the property profile of a rotor's bender from its configuration.

    Layer k covers ``0 <= x < length_fraction_k * L`` (stepped taper: outer sheets shorter); the
    width varies linearly from ``width_root`` to ``width_tip``.

    Parameters
    ----------
    rotor : Rotor
        Configuration (``rotor.bender``, ``rotor.materials``).
    bond_thickness, bond_modulus, bond_density : float
        Optional adhesive film beneath each sheet [m, Pa, kg/m^3]; the configurations neglect it
        (see docs/bender.md).

    Returns
    -------
    BenderProfile
    """
    b = rotor.bender
    mats = rotor.materials
    shim = mats[b.shim_material]
    layers = b.layers
    frac = np.array([ly.length_fraction for ly in layers])
    breaks = np.unique(np.concatenate([[0.0, 1.0], frac])) * b.free_length
    t, side, sig, dep = sheet_arrays(rotor)
    e = np.array([mats[ly.material].youngs_modulus for ly in layers])
    rho = np.array([mats[ly.material].density for ly in layers])
    d31 = np.array([mats[ly.material].d31 for ly in layers])
    sections = []
    for lo, hi in zip(breaks[:-1], breaks[1:], strict=True):
        mid = 0.5 * (lo + hi)
        present = frac * b.free_length > mid
        sections.append(laminate_section(b.shim_thickness, shim.youngs_modulus, shim.density,
                                         t, e, rho, d31, side, sig, present, bond_thickness,
                                         bond_modulus, bond_density))
    return BenderProfile(length=b.free_length, width_root=b.width_root, width_tip=b.width_tip,
                         breaks=breaks, sections=tuple(sections), layer_thickness=t,
                         layer_side=side, layer_signal=sig, layer_depoling_field=dep)


def bender_sections(rotor: Rotor, x: ArrayLike) -> dict[str, Array]:
    """EI(x), m(x) and the actuation moment per volt of S1 and S2 along the bender.

    Parameters
    ----------
    rotor : Rotor
        Configuration.
    x : array_like
        Stations from the clamp [m], in [0, L].

    Returns
    -------
    dict
        ``stiffness`` [N m^2], ``mass`` [kg/m], ``moment_s1``, ``moment_s2`` [N m/V],
        ``width`` [m].
    """
    prof = bender_profile(rotor)
    xa = np.asarray(x, dtype=float)
    return {"stiffness": prof.stiffness(xa), "mass": prof.mass(xa),
            "moment_s1": prof.actuation_moment(xa, 0), "moment_s2": prof.actuation_moment(xa, 1),
            "width": prof.width(xa)}


# --------------------------------------------------------------------------------------------
# Finite-element model
# --------------------------------------------------------------------------------------------

def bender_mesh(breaks: ArrayLike, n_elements: int, conforming: bool = True) -> Array:
    """Node coordinates along the bender [m].

    Parameters
    ----------
    breaks : array_like
        Segment ends from 0 to L [m] (where the layer stack changes).
    n_elements : int
        Number of elements (at least one per segment when ``conforming``).
    conforming : bool
        Put nodes on every break (exact stepping) and share the remaining elements among the
        segments in proportion to their length; else a uniform mesh.
    """
    br = np.asarray(breaks, dtype=float)
    if int(n_elements) != n_elements or n_elements < 1:
        raise InputError(f"n_elements must be a whole number >= 1 (got {n_elements!r})")
    n = int(n_elements)
    if not conforming:
        return np.linspace(br[0], br[-1], n + 1)
    lengths = np.diff(br)
    counts = np.ones(len(lengths), dtype=int)
    for _ in range(max(0, n - len(lengths))):
        counts[np.argmax(lengths / counts - lengths / (counts + 1))] += 1
    pieces = [np.linspace(lo, hi, c + 1)[:-1] for lo, hi, c in zip(br[:-1], br[1:], counts,
                                                                      strict=True)]
    return np.concatenate(pieces + [br[-1:]])


@dataclass(frozen=True)
class BenderModel:
    """Finite-element model of the cantilevered bender (clamp DOFs removed).

    Degrees of freedom ``q = [w_1, w'_1, ..., w_n, w'_n]`` at the nodes after the clamp.
    Equation of motion (paper eq. 24)::

        M q'' + C q' + K q = P [S1(t), S2(t)] + g h(t)

    with ``g = tip / d`` the generalized force of a hinge moment h acting on the flap, and the
    flap angle ``delta = g @ q`` (eq. 15).

    Attributes
    ----------
    nodes : ndarray
        All node coordinates from the clamp [m] (node 0 is clamped).
    stiffness : ndarray
        K = K_elastic + omega^2 K_centrifugal [N/m, N, N m].
    elastic_stiffness : ndarray
        Bending stiffness matrix [N/m, N, N m].
    centrifugal_stiffness : ndarray
        Geometric stiffness of T_CF per unit omega^2 [kg m, ...] (so K(Omega) is cheap).
    mass : ndarray
        Mass matrix [kg, kg m, kg m^2], including the flap inertia I_delta/d^2 at the tip when
        ``flap_inertia`` was requested.
    piezo_load : ndarray, shape (2, n_dof)
        Generalized load per volt of S1 (row 0) and S2 (row 1) [N/V, N m/V].
    tip : ndarray, shape (n_dof,)
        Selector of the tip displacement: ``w_tip = tip @ q``.
    linkage_arm : float
        Linkage arm d [m].
    omega : float
        Rotor speed used for ``stiffness`` [rad/s].
    tip_mass : float
        Mass added at the tip [kg] (I_delta/d^2 or 0).
    """

    nodes: Array
    stiffness: Array
    elastic_stiffness: Array
    centrifugal_stiffness: Array
    mass: Array
    piezo_load: Array
    tip: Array
    linkage_arm: float
    omega: float
    tip_mass: float

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return len(self.tip)

    @property
    def flap_selector(self) -> Array:
        """Row vector g with ``delta = g @ q`` [rad/m]; also the load per unit hinge moment."""
        return self.tip / self.linkage_arm

    def stiffness_at(self, omega: float) -> Array:
        """Stiffness matrix at another rotor speed [rad/s]."""
        return self.elastic_stiffness + omega**2 * self.centrifugal_stiffness


def _assemble(nodes: Array, prof: BenderProfile, root_offset: float,
              npts: int = 6) -> tuple[Array, Array, Array, Array]:
    """Assemble K_elastic, K_centrifugal (per Omega^2), M and the piezo loads on a mesh.

    The same element integrals as :func:`smartrotor.physics.structure.fem.bending_element` and
    :func:`~smartrotor.physics.structure.fem.hermite_moment_load` (Hermite cubics, Gauss-Legendre),
    evaluated for all elements at once.
    """
    ne = len(nodes) - 1
    le = np.diff(nodes)[:, None]
    xi, w = gauss_points(npts)
    xq = nodes[:-1, None] + le * xi
    n, dn, d2n = hermite(np.broadcast_to(xi, xq.shape), le)
    wt = w * le
    ke = np.einsum("eq,eqi,eqj->eij", wt * prof.stiffness(xq), d2n, d2n)
    kg = np.einsum("eq,eqi,eqj->eij", wt * prof.tension(xq, 1.0, root_offset), dn, dn)
    me = np.einsum("eq,eqi,eqj->eij", wt * prof.mass(xq), n, n)
    moments = np.stack([prof.actuation_moment(xq, 0), prof.actuation_moment(xq, 1)])
    pe = np.einsum("seq,eqi->sei", wt * moments, d2n)
    ndof = 2 * (ne + 1)
    k_glob, g_glob, m_glob = np.zeros((3, ndof, ndof))
    p_glob = np.zeros((2, ndof))
    dofs = 2 * np.arange(ne)[:, None] + np.arange(4)               # (ne, 4), element order
    for glob, blocks in ((k_glob, ke), (g_glob, kg), (m_glob, me)):
        np.add.at(glob, (dofs[:, :, None], dofs[:, None, :]), blocks)
    np.add.at(p_glob, (slice(None), dofs), pe)
    return k_glob, g_glob, m_glob, p_glob


def bender_model(rotor: Rotor | str, omega: float = 0.0, n_elements: int | None = None,
                 flap_inertia: bool = True, conforming: bool = True,
                 profile: BenderProfile | None = None) -> BenderModel:
    """Assemble the bender's mass, stiffness and piezo load (paper eqs. 16-24).

    Parameters
    ----------
    rotor : Rotor or str
        Configuration (or a bundled name).
    omega : float
        Rotor speed for the centrifugal tension [rad/s].
    n_elements : int, optional
        Number of elements (default ``rotor.analysis.n_bender_elements``).
    flap_inertia : bool
        Attach the flap inertia about the hinge as a tip mass I_delta/d^2 (the inertial hinge
        moment, eq. 25, through eq. 15).
    conforming : bool
        Nodes on the layer steps (see :func:`bender_mesh`).
    profile : BenderProfile, optional
        Precomputed property profile (default from the configuration).

    Returns
    -------
    BenderModel
    """
    rotor = load_rotor(rotor)
    if not math.isfinite(omega):
        raise InputError(f"omega must be finite (got {omega!r})")
    prof = profile if profile is not None else bender_profile(rotor)
    n = rotor.analysis.n_bender_elements if n_elements is None else n_elements
    nodes = bender_mesh(prof.breaks, n, conforming)
    x0 = rotor.bender.root_aft_of_elastic_axis
    k_e, k_g, m_g, p = _assemble(nodes, prof, x0)
    ndof = 2 * len(nodes)
    free = slice(2, ndof)
    k_e, k_g, m_g, p = k_e[free, free], k_g[free, free], m_g[free, free], p[:, free]
    tip = np.zeros(ndof - 2)
    tip[-2] = 1.0
    d = rotor.bender.linkage_arm
    tip_mass = rotor.flap.inertia_about_hinge / d**2 if flap_inertia else 0.0
    m_g = m_g + tip_mass * np.outer(tip, tip)
    return BenderModel(nodes=nodes, stiffness=k_e + omega**2 * k_g, elastic_stiffness=k_e,
                       centrifugal_stiffness=k_g, mass=m_g, piezo_load=p, tip=tip,
                       linkage_arm=d, omega=float(omega), tip_mass=tip_mass)


@dataclass(frozen=True)
class Modes:
    """Natural modes of a bender model.

    Attributes
    ----------
    omega : ndarray
        Natural circular frequencies [rad/s], lowest first.
    shapes : ndarray, shape (n_dof, n)
        Mass-normalized mode shapes (``shapes.T @ M @ shapes = I``).
    """

    omega: Array
    shapes: Array

    @property
    def frequency_hz(self) -> Array:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)


def bender_modes(model: BenderModel, n: int | None = None, omega: float | None = None) -> Modes:
    """Lowest natural modes of the bender (generalized symmetric eigenproblem K phi = w^2 M phi).

    Parameters
    ----------
    model : BenderModel
    n : int, optional
        Number of modes (default all).
    omega : float, optional
        Rotor speed [rad/s] (default the model's).
    """
    k = model.stiffness if omega is None else model.stiffness_at(omega)
    nmax = model.n_dof if n is None else int(n)
    if not 1 <= nmax <= model.n_dof:
        raise InputError(f"n must be between 1 and {model.n_dof} (got {n!r})")
    lam, phi = scipy.linalg.eigh(k, model.mass, subset_by_index=[0, nmax - 1])
    return Modes(omega=np.sqrt(np.maximum(lam, 0.0)), shapes=phi)


def modal_damping_matrix(mass: Array, modes: Modes, zeta: float | ArrayLike) -> Array:
    """Damping matrix with modal damping ratios zeta on the given modes (paper eq. 24).

    ``C = M Phi diag(2 zeta_r omega_r) Phi^T M`` with mass-normalized Phi, so that
    ``Phi^T C Phi = diag(2 zeta_r omega_r)``; modes not in ``modes`` are undamped.

    Parameters
    ----------
    mass : ndarray
        Mass matrix [kg ...].
    modes : Modes
        Mass-normalized modes.
    zeta : float or array_like
        Damping ratio(s) [-], one per mode or one for all.
    """
    z = np.broadcast_to(np.asarray(zeta, dtype=float), modes.omega.shape)
    if np.any(z < 0) or np.any(z >= 1):
        raise InputError(f"zeta must lie in [0, 1) (got {zeta!r})")
    mp = mass @ modes.shapes
    return (mp * (2.0 * z * modes.omega)) @ mp.T


# --------------------------------------------------------------------------------------------
# Static and bench response
# --------------------------------------------------------------------------------------------

def tip_stiffness(model: BenderModel) -> float:
    """Return the static stiffness of the bender tip to a tip force [N/m] (3 EI/L^3 if uniform)."""
    return float(1.0 / (model.tip @ np.linalg.solve(model.stiffness, model.tip)))


def free_tip_deflection(model: BenderModel) -> Array:
    """Free tip deflection per volt of S1 and of S2 [m/V] (no tip load)."""
    q = np.linalg.solve(model.stiffness, model.piezo_load.T)
    return model.tip @ q


def block_force(model: BenderModel) -> Array:
    """Blocked tip force per volt of S1 and of S2 [N/V]: the tip force holding w_tip = 0."""
    return free_tip_deflection(model) * tip_stiffness(model)


@dataclass(frozen=True)
class StaticPerformance:
    """Static force-stroke figures of a bender at a drive (amplitudes are half peak-to-peak).

    Attributes
    ----------
    free_tip_deflection : float
        Free tip stroke amplitude [m].
    block_force : float
        Block force amplitude [N].
    tip_stiffness : float
        Tip stiffness [N/m].
    flap_static_amplitude : float
        Free stroke / linkage arm [rad] (eq. 15, no external hinge moment).
    peak_field_against_polarization : float
        Largest field against the polarization over all sheets [V/m].
    depoling_field : float
        Depoling limit of that sheet [V/m].
    """

    free_tip_deflection: float
    block_force: float
    tip_stiffness: float
    flap_static_amplitude: float
    peak_field_against_polarization: float
    depoling_field: float


def _half_peak_to_peak(per_volt: Array, v_rms: float, n: float, samples: int = 4001) -> float:
    theta = np.linspace(0.0, 2.0 * np.pi, samples)
    s1, s2 = drive.ac_bias_signals(theta / (2.0 * np.pi), v_rms, n, 1.0)
    y = per_volt[0] * s1 + per_volt[1] * s2
    return float(0.5 * (y.max() - y.min()))


def sheet_arrays(rotor: Rotor) -> tuple[Array, Array, Array, Array]:
    """Return the bender's piezo sheets as arrays, for :func:`drive.check_depoling`.

    Parameters
    ----------
    rotor : Rotor

    Returns
    -------
    thickness, side, signal, depoling_field : ndarray
        Per sheet: thickness [m], side of the shim (+1 top, -1 bottom), drive signal (0 = S1,
        1 = S2) and the depoling field of its material [V/m].
    """
    mats = rotor.materials
    layers = rotor.bender.layers
    return (np.array([ly.thickness for ly in layers]),
            np.array([_SIDE[ly.side] for ly in layers]),
            np.array([_SIGNAL[ly.signal] for ly in layers]),
            np.array([mats[ly.material].depoling_field for ly in layers]))


def depoling_check(rotor: Rotor, v_rms: float, ac_bias: float) -> Array:
    """Peak field against the polarization of each sheet [V/m]; InputError if one would depole.

    Needs the sheets only (not the laminate sections of :func:`bender_profile`), so it is cheap
    enough to run on every drive of an assembled model.
    """
    return drive.check_depoling(v_rms, ac_bias, *sheet_arrays(rotor))


def static_performance(rotor: Rotor | str, v_rms: float | None = None,
                       ac_bias: float | None = None, omega: float = 0.0,
                       n_elements: int | None = None) -> StaticPerformance:
    """Free stroke, block force and static flap amplitude at a drive (refuses depoling drives).

    Parameters
    ----------
    rotor : Rotor or str
    v_rms : float, optional
        Input rms of the drive sine [V] (default ``drive.rated_voltage_rms``).
    ac_bias : float, optional
        Ac-bias amplification N (default ``drive.ac_bias``; 1 = pure sine).
    omega : float
        Rotor speed [rad/s] (centrifugal stiffening).
    n_elements : int, optional
        Elements (default from the configuration).

    Raises
    ------
    InputError
        If the drive exceeds the depoling field of a sheet (message contains "depoling").
    """
    rotor = load_rotor(rotor)
    v = rotor.drive.rated_voltage_rms if v_rms is None else v_rms
    n = rotor.drive.ac_bias if ac_bias is None else ac_bias
    fields = depoling_check(rotor, v, n)
    prof = bender_profile(rotor)
    model = bender_model(rotor, omega, n_elements, flap_inertia=False, profile=prof)
    k_tip = tip_stiffness(model)
    free = _half_peak_to_peak(free_tip_deflection(model), v, n)
    i = int(np.argmax(fields / prof.layer_depoling_field))
    return StaticPerformance(free_tip_deflection=free, block_force=free * k_tip,
                             tip_stiffness=k_tip, flap_static_amplitude=free / model.linkage_arm,
                             peak_field_against_polarization=float(fields.max()),
                             depoling_field=float(prof.layer_depoling_field[i]))


def harmonic_response(model: BenderModel, load: ArrayLike, frequency_hz: float,
                      damping: Array | None = None) -> Array:
    """Complex amplitude q of ``M q'' + C q' + K q = Re(load e^{i w t})``.

    Parameters
    ----------
    model : BenderModel
    load : array_like, complex, shape (n_dof,)
        Load amplitude [N, N m].
    frequency_hz : float
        Excitation frequency [Hz].
    damping : ndarray, optional
        Damping matrix C [N s/m ...] (default none).
    """
    w = 2.0 * np.pi * frequency_hz
    dyn = model.stiffness - w**2 * model.mass + 0j
    if damping is not None:
        dyn = dyn + 1j * w * damping
    return np.linalg.solve(dyn, np.asarray(load, dtype=complex))


def bench_flap_amplitude(rotor: Rotor | str, frequency_hz: float, v_rms: float | None = None,
                         ac_bias: float | None = None, zeta: float | None = None,
                         n_elements: int | None = None, k_max: int = 8) -> float:
    """Flap amplitude on the bench (0 rpm, no air load): bender + flap inertia, modal damping.

    Solves eq. 24 with Omega = 0 and the hinge moment reduced to the inertial one (eq. 25, as the
    tip mass I_delta/d^2), harmonic by harmonic for the drive's Fourier series (the mean and even
    harmonics of S1 and S2 cancel on a symmetric bender), and returns the half peak-to-peak of
    delta(t) = w_tip(t)/d.

    Parameters
    ----------
    rotor : Rotor or str
    frequency_hz : float
        Drive frequency [Hz].
    v_rms, ac_bias : float, optional
        Drive (defaults from ``rotor.drive``).
    zeta : float, optional
        Modal damping ratio (default ``rotor.damping.actuator_modal_damping``) applied to the
        ``rotor.analysis.n_actuator_modes`` lowest modes.
    n_elements : int, optional
        Elements (default from the configuration).
    k_max : int
        Highest drive harmonic kept.

    Returns
    -------
    float
        Flap amplitude [rad] (half peak-to-peak).
    """
    rotor = load_rotor(rotor)
    if not (math.isfinite(frequency_hz) and frequency_hz > 0):
        raise InputError(f"frequency_hz must be > 0 (got {frequency_hz!r})")
    v = rotor.drive.rated_voltage_rms if v_rms is None else v_rms
    n = rotor.drive.ac_bias if ac_bias is None else ac_bias
    z = rotor.damping.actuator_modal_damping if zeta is None else zeta
    depoling_check(rotor, v, n)
    model = bender_model(rotor, 0.0, n_elements, flap_inertia=True)
    modes = bender_modes(model, min(rotor.analysis.n_actuator_modes, model.n_dof))
    c = modal_damping_matrix(model.mass, modes, z)
    coef = drive.ac_bias_harmonics(v, n, k_max)
    g = model.flap_selector
    theta = np.linspace(0.0, 2.0 * np.pi, 2001)
    delta = np.full_like(theta, g @ np.linalg.solve(model.stiffness, model.piezo_load.T
                                                    @ coef[:, 0].real))
    for k in range(1, k_max + 1):
        if not np.any(coef[:, k]):
            continue
        q = harmonic_response(model, model.piezo_load.T @ coef[:, k], k * frequency_hz, c)
        delta += np.real((g @ q) * np.exp(1j * k * theta))
    return float(0.5 * (delta.max() - delta.min()))
