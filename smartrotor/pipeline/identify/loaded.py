"""ζ and μ from loaded ring-downs (rpm > 0): viscous and Coulomb decay of one record separated.

:func:`smartrotor.signal.damping.coulomb_waveform_fit` separates them; the dead band
``Δ = F_c/k`` gives the friction moment ``|h_f| = Δ I ω_n²`` with the flap mode's inertia
``I = 1/r_δ²`` from the model, and μ follows from the hinge normal force of eq. 27.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import special

from smartrotor.config import Rotor
from smartrotor.errors import InputError, SmartrotorError
from smartrotor.physics.condition import Overrides, operating_point
from smartrotor.physics.coupled import CoupledModel, flap_mode
from smartrotor.physics.hinge import flap_friction_magnitude
from smartrotor.pipeline.identify.forced import MU_RANGE
from smartrotor.pipeline.identify.ringdown import record_channels, ringdown_exclusion, ringdown_rpm
from smartrotor.pipeline.identify.tables import CONFIDENCE, METHODS, point_row, row_flag
from smartrotor.pipeline.points import ENVIRONMENT
from smartrotor.units import rpm_to_rad_s


@dataclass
class LoadedRingdown:
    """One loaded ring-down analysed (a row of ``identification_points.csv``)."""

    row: Mapping[str, Any]
    bearing: bool
    exclusion: str = ""
    zeta_decay: float = math.nan
    zeta_decay_std: float = math.nan
    zeta_model: float = math.nan
    zeta_model_std: float = math.nan
    frequency_hz: float = math.nan
    delta: float = math.nan
    delta_std: float = math.nan
    moment: float = math.nan
    mu: float = math.nan
    mu_std: float = math.nan
    half_cycles: int = 0
    note: str = ""


def analyse_loaded_ringdown(rotor: Rotor, row: Mapping[str, Any], facility: str,
                            record: tuple[np.ndarray, np.ndarray | None, float],
                            coupling: str = "none") -> LoadedRingdown:
    """ζ and μ from one ring-down with the hinge loaded (rpm > 0).

    The viscous + Coulomb single-mode decay is fitted to the record's waveform
    (:func:`smartrotor.signal.damping.coulomb_waveform_fit`): ζ of the decay and the dead band
    ``Δ = F_c/k`` [rad].  The friction moment is ``|h_f| = Δ I ω_n²`` with ω_n from the fit and
    the inertia of the flap mode ``I = 1/r_δ²`` (r_δ: flap rotation of the mass-normalised first
    actuator mode of the model at this rotor speed), and ``μ = |h_f| / |h_f|(μ = 1)`` from
    eq. 27 at the run sheet's rotor speed and bearing.  The decay's ζ includes what the air
    adds to the mode (in hover); the model's modal ζ is the one whose flap-mode eigenvalue has
    that damping ratio (two eigen-analyses, linear in between).

    Parameters
    ----------
    rotor : Rotor
    row : mapping
        The row of ``ringdowns.csv``.
    facility : {"hover_stand", "vacuum_chamber"}
    record : (flap [rad], drive [V] or None, sample rate [Hz])
    coupling : str
        Blade coupling of the ring-down's model (``"none"``: the actuator mode alone, as the
        virtual rig's ring-downs).
    """
    from smartrotor.signal.damping import ringdown

    bearing = row_flag(row, "bearing")
    bearing = rotor.friction.bearing_installed if bearing is None else bearing
    out = LoadedRingdown(row=row, bearing=bearing)
    flap, drive, fs = record
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            res = ringdown(np.degrees(flap), fs, drive=drive, n_bootstrap=0)
        except InputError as exc:
            out.exclusion = f"too few cycles: no usable free decay ({exc})"
            return out
    fit = res.coulomb
    if fit is None or fit.method != "waveform":
        detail = "; ".join(w for w in res.warnings if "coulomb" in w) or "no fit"
        out.exclusion = f"too few cycles for the viscous + Coulomb fit ({detail})"
        return out
    out.half_cycles = fit.n_peaks
    if fit.n_peaks < 3:
        out.exclusion = (f"too few cycles: the flap sticks after {fit.n_peaks} half cycle(s); "
                         "three are needed to separate viscous from Coulomb damping")
        return out
    zeta, delta = fit.zeta, math.radians(fit.friction_amplitude)
    out.zeta_decay, out.zeta_decay_std = zeta, fit.zeta_std
    out.delta, out.delta_std = delta, math.radians(fit.friction_amplitude_std)
    out.frequency_hz = fit.frequency_hz
    if fit.rms_residual > 3.0 * math.degrees(res.window.noise) * 1.0:
        out.note = (f"the single-mode decay leaves {fit.rms_residual:.2g} deg rms "
                    f"({fit.rms_residual / math.degrees(res.window.noise):.1f}x the noise)")
    rpm = ringdown_rpm(row)
    omega = rpm_to_rad_s(rpm)
    try:
        cond, _ = operating_point(rotor, rpm=rpm, excitation_hz=fit.frequency_hz,
                                  voltage_rms=0.0, environment=ENVIRONMENT[facility],
                                  bearing=bearing, coupling=coupling)
        model = _assemble(rotor, cond)
        per_unit = flap_friction_magnitude(rotor, omega, bearing, mu=1.0)
    except SmartrotorError as exc:
        out.exclusion = f"model: {exc}"
        return out
    inertia = 1.0 / float(model.delta_row[0]) ** 2
    omega_n = 2 * math.pi * fit.frequency_hz / math.sqrt(1.0 - zeta * zeta)
    out.moment = delta * inertia * omega_n**2
    out.mu = out.moment / per_unit
    rel = fit.friction_amplitude_std / fit.friction_amplitude if fit.friction_amplitude > 0 \
        else math.inf
    out.mu_std = out.mu * rel if math.isfinite(rel) else math.inf
    if not fit.friction_amplitude > 0:
        out.exclusion = "no Coulomb decrement found (the fit's dead band is zero)"
    # modal ζ of the model whose flap mode decays as measured
    z0 = rotor.damping.actuator_modal_damping
    try:
        lam0 = flap_mode(model)[0]
        model1 = _assemble(Overrides(zeta=min(z0 * 1.1 + 1e-3, 0.99)).apply(rotor), cond)
        lam1 = flap_mode(model1)[0]
        zm0, zm1 = -lam0.real / abs(lam0), -lam1.real / abs(lam1)
        slope = (zm1 - zm0) / (min(z0 * 1.1 + 1e-3, 0.99) - z0)
        out.zeta_model = z0 + (zeta - zm0) / slope
        out.zeta_model_std = fit.zeta_std / abs(slope)
    except (SmartrotorError, np.linalg.LinAlgError, ZeroDivisionError) as exc:
        out.note = (out.note + "; " if out.note else "") + f"modal zeta not mapped: {exc}"
    return out


def _assemble(rotor: Rotor, condition) -> CoupledModel:
    from smartrotor.physics.coupled import assemble

    return assemble(rotor, condition)


def _combine(values: Sequence[float], stds: Sequence[float]) -> tuple[float, float, str]:
    """Inverse-variance mean of independent estimates and its standard uncertainty.

    The uncertainty is scaled by the Birge ratio √(χ²/(n − 1)) when the estimates scatter more
    than their own uncertainties allow.
    """
    v, s = np.asarray(values, dtype=float), np.asarray(stds, dtype=float)
    if v.size == 1 or not np.all(np.isfinite(s) & (s > 0)):
        return float(v.mean()), float(s[0]) if v.size == 1 else float(v.std(ddof=1)), \
            "one record" if v.size == 1 else "mean of the records, their spread"
    w = 1.0 / s**2
    mean = float(np.sum(w * v) / np.sum(w))
    u = float(1.0 / math.sqrt(np.sum(w)))
    chi2 = float(np.sum(w * (v - mean) ** 2))
    birge = math.sqrt(chi2 / (v.size - 1))
    how = f"inverse-variance mean of {v.size} records"
    if birge > 1:
        u *= birge
        how += f", scaled by the records' scatter (Birge ratio {birge:.2g})"
    return mean, u, how


def identify_loaded_ringdowns(rotor: Rotor, rows: Sequence[Mapping[str, Any]], facility: str,
                              campaign: str = "", records_dir: str | Path | None = None,
                              coupling: str = "none") -> tuple[list[dict], list[dict]]:
    """μ (per bearing group) and ζ from the campaign's loaded ring-downs (rpm > 0).

    Returns
    -------
    rows : list of dict
        Rows of ``identified.csv`` (method ``loaded_ringdown_coulomb``): one ``zeta`` row and
        one μ row per bearing group present, each with its status.
    points : list of dict
        One row of ``identification_points.csv`` per loaded ring-down.
    """
    records = Path(records_dir) if records_dir is not None else None
    analysed: list[LoadedRingdown] = []
    for row in rows:
        if ringdown_rpm(row) <= 0:
            continue
        bearing = row_flag(row, "bearing")
        bearing = rotor.friction.bearing_installed if bearing is None else bearing
        reason = ringdown_exclusion(row)
        if reason:
            analysed.append(LoadedRingdown(row=row, bearing=bearing, exclusion=reason))
            continue
        rec = record_channels(records, str(row.get("run_id")))
        if rec is None:
            analysed.append(LoadedRingdown(row=row, bearing=bearing, exclusion=(
                f"calibrated record {row.get('run_id')}.h5 not found in {records}")))
            continue
        analysed.append(analyse_loaded_ringdown(rotor, row, facility, rec, coupling))
    points = []
    for a in analysed:
        points.append(point_row(
            campaign, a.row, "loaded_ringdown",
            parameter="mu_bearing" if a.bearing else "mu_no_bearing", bearing=a.bearing,
            used=not a.exclusion, exclusion=a.exclusion or a.note, zeta_decay=a.zeta_decay,
            zeta_decay_std=a.zeta_decay_std, zeta_model=a.zeta_model,
            frequency_hz=a.frequency_hz, friction_amplitude_deg=math.degrees(a.delta),
            friction_amplitude_std_deg=math.degrees(a.delta_std), friction_moment_Nm=a.moment,
            mu=a.mu, mu_std=a.mu_std, half_cycles=a.half_cycles))
    if not analysed:
        return [], points
    out = []
    method = METHODS["loaded_ringdown"]
    z95 = special.ndtri(0.5 + CONFIDENCE / 2)
    for bearing in sorted({a.bearing for a in analysed}):
        group = [a for a in analysed if a.bearing == bearing]
        ok = [a for a in group if not a.exclusion and math.isfinite(a.mu)]
        name = "mu_bearing" if bearing else "mu_no_bearing"
        row = {"campaign": campaign, "parameter": name, "method": method, "n": len(ok),
               "value": math.nan, "ci_low": math.nan, "ci_high": math.nan,
               "identifiable": False, "status": "ok", "reason": "", "details": ""}
        if not ok:
            row["status"] = "no_data"
            row["reason"] = "no usable loaded ring-down: " + "; ".join(
                f"{a.row.get('run_id')}: {a.exclusion}" for a in group)
        else:
            mu, u, how = _combine([a.mu for a in ok], [a.mu_std for a in ok])
            row.update(value=mu, ci_low=max(mu - z95 * u, 0.0), ci_high=mu + z95 * u,
                       identifiable=math.isfinite(u))
            row["details"] = (f"dead band of the viscous + Coulomb waveform fit x flap-mode "
                              f"inertia x omega_n^2 / eq. 27 normal force; {how}; "
                              + ", ".join(f"{a.row.get('run_id')} {a.mu:.4g} at "
                                          f"{ringdown_rpm(a.row):g} rpm" for a in ok))
            bad = [a for a in group if a.exclusion]
            if bad:
                row["details"] += "; left out: " + "; ".join(
                    f"{a.row.get('run_id')}: {a.exclusion}" for a in bad)
            if mu > MU_RANGE[1]:
                # e.g. a run sheet's rpm off by a factor (the normal force goes with rpm^2)
                row.update(status="at_bound", identifiable=False,
                           reason=f"mu = {mu:.4g} is beyond the plausible range "
                                  f"{MU_RANGE[0]:g}-{MU_RANGE[1]:g} of a hinge friction "
                                  "coefficient: check the ring-downs' rpm and the flap "
                                  "calibration")
            elif mu < MU_RANGE[0]:
                row.update(status="at_bound", identifiable=False,
                           reason=f"mu = {mu:.4g}: below {MU_RANGE[0]:g}, friction smaller "
                                  "than these ring-downs resolve (its dead band is lost in the "
                                  "viscous decay)")
        out.append(row)
    okz = [a for a in analysed if not a.exclusion and math.isfinite(a.zeta_model)]
    zrow = {"campaign": campaign, "parameter": "zeta", "method": method, "n": len(okz),
            "value": math.nan, "ci_low": math.nan, "ci_high": math.nan, "identifiable": False,
            "status": "ok", "reason": "", "details": ""}
    if not okz:
        zrow["status"] = "no_data"
        zrow["reason"] = "no usable loaded ring-down"
    else:
        z, u, how = _combine([a.zeta_model for a in okz], [a.zeta_model_std for a in okz])
        zrow.update(value=z, ci_low=z - z95 * u, ci_high=z + z95 * u,
                    identifiable=math.isfinite(u))
        zrow["details"] = (f"modal zeta of the model whose flap mode decays as fitted; {how}; "
                           "decay zeta " + ", ".join(f"{a.zeta_decay:.4g}" for a in okz))
        if not 0.0 < z < 1.0:
            zrow.update(status="at_bound", identifiable=False,
                        reason=f"zeta = {z:.4g} is not that of a decaying, oscillating mode "
                               "(0 < zeta < 1)")
    out.append(zrow)
    return out, points
