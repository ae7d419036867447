"""Blade root loads by force summation (paper sec. III.D.3: "hub loads ... by a force summation").

The oscillatory loads at the blade root are the integrals over the span of the external loads
minus the inertial loads, with the flap's loads added at its station (its lift at the lattice's
strips with the finite-span flap loads, :func:`smartrotor.physics.coupled.flap_span_loads`):

- vertical shear ``S = int (l - m w'' + m x_I phi'') dr + L_flap + S_flap delta'' - t1 . q_a''``,
- flap bending moment at the clamp
  ``M = int (r - r0)(l - m w'' + m x_I phi'') dr - Omega^2 int m r w dr + (r_f - r0)(...)``
  (the centrifugal force on the deflected blade pulls it back towards the plane of rotation),
- torque from the induced drag of the lift perturbation, ``Q = int r phi_i l dr`` with the trim
  inflow angle ``phi_i = v_i / (Omega r)`` (profile-drag changes neglected).

Every load is a linear function of the modal coordinates, their rates and accelerations and the
aerodynamic states; :func:`load_rows` returns those rows so harmonics follow exactly from the
periodic solution's harmonics.  Positive shear is upward (thrust).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from smartrotor.physics.aero.hover import HoverTrim, hover_aero, section_lift
from smartrotor.physics.coupled import CoupledModel, flap_span_loads
from smartrotor.physics.structure.blade import element_dof_table
from smartrotor.physics.structure.fem import gauss_points, hermite, lagrange_quadratic

Array = NDArray[np.float64]
LOADS = ("vertical_shear", "flap_moment", "torque")


@dataclass(frozen=True)
class LoadRows:
    """Root loads as linear functions ``load = Rq q + Rv q' + Ra q'' + Rx x``.

    Each array has one row per load of :data:`LOADS` ([N], [N m], [N m]).
    """

    q: Array
    v: Array
    a: Array
    x: Array

    def harmonic(self, q_k: Array, x_k: Array, omega_k: float) -> Array:
        """Complex amplitudes of the loads at one harmonic of circular frequency ``omega_k``."""
        dyn = self.q + 1j * omega_k * self.v - omega_k**2 * self.a
        out = dyn @ q_k
        if self.x.shape[1]:
            out = out + self.x @ x_k
        return out


def _inertia_rows(model: CoupledModel, npts: int = 6) -> tuple[Array, Array, Array]:
    """Return rows of the blade's inertia integrals on its free DOFs (root element included).

    ``int m (w - x_I phi) dr``, ``int (r - r0) m (w - x_I phi) dr`` and ``int m r w dr``.
    """
    blade = model.blade
    sec = blade.sections
    nodes = sec.nodes
    gx, gw = gauss_points(npts)
    rows = np.zeros((3, blade.n_global))
    # every element at once: (element, Gauss point) arrays, scattered in element order
    le = np.diff(nodes)[:, None]
    r = nodes[:-1, None] + gx * le
    gq = np.broadcast_to(gx, r.shape)
    nw, _, _ = hermite(gq, le)
    nphi, _ = lagrange_quadratic(gq, le[:, :, None])
    iw, ip = element_dof_table(sec.n_elements)
    m_tot = sec.total_mass_per_length[:, None]
    s_struct = (sec.mass_per_length * sec.cg_aft_of_elastic_axis)[:, None]
    wt = gw * le
    for k, weight in enumerate((np.ones_like(r), r - nodes[0])):
        np.add.at(rows[k], iw, np.einsum("eq,eqi->ei", wt * weight * m_tot, nw))
        np.add.at(rows[k], ip, -np.einsum("eq,eqi->ei", wt * weight * s_struct, nphi))
    np.add.at(rows[2], iw, np.einsum("eq,eqi->ei", wt * m_tot * r, nw))
    return tuple(blade.restrict(rows.T).T)


def load_rows(model: CoupledModel, trim: HoverTrim | None = None) -> LoadRows:
    """Root vertical shear, flap moment and torque as rows on ``(q, q', q'', x)``.

    Parameters
    ----------
    model : CoupledModel
        The assembled system (:func:`smartrotor.physics.coupled.assemble`).
    trim : HoverTrim, optional
        Steady hover solution (its inflow gives the induced-drag torque); no torque without it.
    """
    rotor = model.rotor
    sys = model.system
    n, m = sys.n, sys.m
    na = model.n_actuator
    ib = slice(na, n)
    phi_b = model.blade_shapes
    r0 = model.blade.nodes[0]
    omega = model.condition.omega
    rq = np.zeros((3, n))
    rv = np.zeros((3, n))
    ra = np.zeros((3, n))
    rx = np.zeros((3, m))

    # inertial loads of the blade (structural + actuator added mass)
    i_shear, i_moment, cf_moment = _inertia_rows(model)
    ra[0, ib] -= i_shear @ phi_b
    ra[1, ib] -= i_moment @ phi_b
    rq[1, ib] -= omega**2 * (cf_moment @ phi_b)

    # relative motion of the flap (imbalance) and of the bender inside the blade
    f = rotor.flap
    s_flap = f.mass * f.cg_aft_of_hinge
    rel = s_flap * model.delta_row.copy()
    rel[:na] -= model.actuator_translation
    arm = model.rotor.flap_radius - r0
    ra[0] += rel
    ra[1] += arm * rel
    # centrifugal pull-back of the flap's and bender's vertical displacement relative to the blade
    rq[1] += omega**2 * model.rotor.flap_radius * rel

    if model.flap_aero is not None and omega > 0:
        atm = model.atmosphere
        frequency, inflow = model.blade_lift_point
        sl = section_lift(model.blade, hover_aero(rotor), atm, frequency=frequency,
                          inflow=inflow)
        lq = sl.weights @ sl.lift_u
        lv = sl.weights @ sl.lift_udot
        la = sl.weights @ sl.lift_uddot                      # apparent mass (if switched on)
        arm_q = sl.weights * (sl.radii - r0)
        rq[0, ib] += lq @ phi_b
        rv[0, ib] += lv @ phi_b
        ra[0, ib] += la @ phi_b
        rq[1, ib] += (arm_q @ sl.lift_u) @ phi_b
        rv[1, ib] += (arm_q @ sl.lift_udot) @ phi_b
        ra[1, ib] += (arm_q @ sl.lift_uddot) @ phi_b
        if trim is not None:
            lam = np.interp(sl.radii, trim.radii, trim.inflow)
            phi_i = lam * rotor.rotor.radius / sl.radii
            arm_t = sl.weights * sl.radii * phi_i
            rq[2, ib] += (arm_t @ sl.lift_u) @ phi_b
            rv[2, ib] += (arm_t @ sl.lift_udot) @ phi_b
            ra[2, ib] += (arm_t @ sl.lift_uddot) @ phi_b
        # the flap's lift (first output row of the flap section model)
        c_out, d_out = model.flap_aero
        lift_x = c_out[0]
        lift_u = d_out[0]                                    # on (delta, delta', delta'')
        # where the flap's lift acts (the station, or the lattice's strips): its arm about the
        # root and its induced-drag torque r * lambda R / r
        spread = flap_span_loads(rotor)
        r_s = np.asarray(spread.radii)
        share = np.asarray(spread.lift_distribution)
        arm_f = float(share @ (r_s - r0))
        torque_f = float(share @ np.interp(r_s, trim.radii, trim.inflow)) * rotor.rotor.radius \
            if trim is not None else 0.0
        for k, factor in enumerate((1.0, arm_f, torque_f)):
            rx[k] += factor * lift_x
            rq[k] += factor * lift_u[0] * model.delta_row
            rv[k] += factor * lift_u[1] * model.delta_row
            ra[k] += factor * lift_u[2] * model.delta_row
    return LoadRows(rq, rv, ra, rx)
