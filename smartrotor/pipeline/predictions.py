"""The coupled model at every test point of a campaign (``predictions.csv``).

A campaign's ``test_points.csv`` (one row per response record: run-sheet fields and the measured
rotor speed) is turned into the model's prediction at the same conditions, so that measurement
and model can be correlated row by row (join on ``run_id``).  The conditions are taken from the
test itself where it measured them (rotor speed from the 1/rev pulse, drive frequency from the
drive channel) and from the run sheet otherwise; the facility sets the environment
(``hover_stand`` → hover in sea-level air, ``vacuum_chamber`` → vacuum at 3 mbar).

Every row says which conditions and parameters were used (rotor file and its SHA-256, friction
coefficient, actuator damping, bearing, software version) and whether the solution converged and
is stable; a row whose inputs are missing or rejected by the model carries the reason in
``error`` instead of numbers.  Nothing here reads records or knows about the physics beyond
:func:`smartrotor.predict`.

Each row carries the model twice: at the configured parameters (``flap_amplitude_deg``, ``mu``,
``zeta``, ...) and, when the campaign's ``identified.csv`` (:mod:`smartrotor.pipeline.identify`)
is given, at the identified ones (``flap_amplitude_identified_deg``, ``mu_identified``,
``zeta_identified``, ...; ``identified_source`` says which parameters were identified, how, and
which stayed as configured).  The identification reads only the measurements, so the workflow
stays acyclic: test points → identified.csv → predictions.csv.
"""

from __future__ import annotations

import csv
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor._version import __version__
from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import ConfigError, InputError, SmartrotorError
from smartrotor.fileio import read_csv, sha256_of, write_csv
from smartrotor.physics.model import ModelCache, predict
from smartrotor.pipeline.campaigns import rotor_file
from smartrotor.pipeline.identified import identified_rotor
from smartrotor.pipeline.points import conditions
from smartrotor.records.campaign import CampaignConfig, load_campaign

#: Columns of predictions.csv: identification, conditions used, model outputs, provenance.
COLUMNS = [
    "run_id", "series", "status",
    "rpm", "excitation_hz", "harmonic", "voltage_rms", "ac_bias", "collective_deg", "bearing",
    "environment",
    "flap_amplitude_deg", "flap_phase_deg", "flap_half_peak_to_peak_deg",
    "root_vertical_shear_amplitude_N", "root_vertical_shear_phase_deg", "thrust_amplitude_N",
    "root_flap_moment_amplitude_Nm", "root_torque_amplitude_Nm",
    "tip_twist_amplitude_deg", "steady_thrust_per_blade_N",
    "converged", "stable", "within_model_range", "time_elements",
    "mu", "zeta", "friction_moment_Nm", "solver",
    "flap_amplitude_identified_deg", "flap_phase_identified_deg",
    "flap_half_peak_to_peak_identified_deg", "thrust_amplitude_identified_N",
    "root_vertical_shear_amplitude_identified_N", "root_flap_moment_amplitude_identified_Nm",
    "converged_identified", "stable_identified", "within_model_range_identified",
    "mu_identified", "zeta_identified",
    "friction_moment_identified_Nm", "identified_source", "error_identified",
    "rotor", "rotor_file", "rotor_sha256", "software_version", "error",
]
#: model outputs repeated at the identified parameters (column name with ``_identified``)
IDENTIFIED_OUTPUTS = {
    "flap_amplitude_deg": "flap_amplitude_identified_deg",
    "flap_phase_deg": "flap_phase_identified_deg",
    "flap_half_peak_to_peak_deg": "flap_half_peak_to_peak_identified_deg",
    "thrust_amplitude_N": "thrust_amplitude_identified_N",
    "root_vertical_shear_amplitude_N": "root_vertical_shear_amplitude_identified_N",
    "root_flap_moment_amplitude_Nm": "root_flap_moment_amplitude_identified_Nm",
    "converged": "converged_identified",
    "stable": "stable_identified",
    "within_model_range": "within_model_range_identified",
    "friction_moment_Nm": "friction_moment_identified_Nm",
}

_OUTPUTS = [
    "flap_amplitude_deg", "flap_phase_deg", "flap_half_peak_to_peak_deg",
    "root_vertical_shear_amplitude_N", "root_vertical_shear_phase_deg", "thrust_amplitude_N",
    "root_flap_moment_amplitude_Nm", "root_torque_amplitude_Nm", "tip_twist_amplitude_deg",
    "steady_thrust_per_blade_N", "converged", "stable", "within_model_range", "time_elements",
    "friction_moment_Nm",
    "solver",
]


def _model_error(p: Any) -> str:
    if not p.converged:
        return "solution did not converge"
    if not p.stable:
        return ("coupled system unstable at this condition (flutter or unstable periodic "
                "solution); the periodic response would not be observed")
    if not p.within_model_range:
        return f"beyond the model's range: {p.model_range_note}"
    return ""


#: what the numerics raise on conditions they cannot take (an overflow, a singular matrix)
#: the model failing at a condition (MemoryError: a discretisation too large for this machine)
NUMERICAL_FAILURES = (ArithmeticError, np.linalg.LinAlgError, ValueError, MemoryError)


def _numerical_error(exc: BaseException) -> str:
    return (f"the model failed at these conditions ({type(exc).__name__}: {exc}); check the "
            "run sheet's values")


def predict_test_points(rotor: Rotor, rows: list[Mapping[str, Any]], facility: str,
                        provenance: Mapping[str, Any] | None = None,
                        identified: tuple[Rotor, str] | None = None) -> list[dict[str, Any]]:
    """Predict every test point; one output row per input row, in order.

    Rows sharing a rotor speed, collective and bearing reuse the assembled model (as
    :func:`smartrotor.predict_sweep`).  A row the model cannot take (missing field, non-physical
    value, drive beyond the depoling limit) gets its reason in ``error`` and no numbers.

    Parameters
    ----------
    rotor : Rotor
        The configuration (the configured model).
    rows : list of mapping
        Rows of ``test_points.csv``.
    facility : {"hover_stand", "vacuum_chamber"}
    provenance : mapping, optional
        Columns written into every row (rotor file, SHA-256, version).
    identified : (Rotor, str), optional
        The rotor with the identified parameters and the text of ``identified_source``; the
        ``*_identified*`` columns are its predictions (empty without it).
    """
    cache = ModelCache()
    cache_identified = ModelCache()
    extra = dict(provenance or {})
    out = []
    for row in rows:
        rec: dict[str, Any] = {"run_id": row.get("run_id"), "series": row.get("series"),
                               "status": row.get("status"), **extra}
        if identified is not None:
            rec["identified_source"] = identified[1]
        try:
            kw = conditions(row, facility)
            rec.update(kw)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)   # reported in the row
                p = predict(rotor, cache=cache, **kw)
        except SmartrotorError as exc:
            rec["error"] = str(exc)
            out.append(rec)
            continue
        except NUMERICAL_FAILURES as exc:
            # conditions the checks let through but the numerics cannot take: this row fails,
            # with the reason, not the campaign
            rec["error"] = _numerical_error(exc)
            out.append(rec)
            continue
        rec["harmonic"] = kw["excitation_hz"] / (kw["rpm"] / 60.0) if kw["rpm"] > 0 else None
        rec["bearing"] = p.parameters["bearing"]
        rec["mu"] = p.parameters["mu"]
        rec["zeta"] = p.parameters["zeta"]
        rec.update({k: getattr(p, k) for k in _OUTPUTS})
        rec["error"] = _model_error(p) or None
        if identified is not None:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    q = predict(identified[0], cache=cache_identified, **kw)
            except SmartrotorError as exc:
                rec["error_identified"] = str(exc)
            except NUMERICAL_FAILURES as exc:
                rec["error_identified"] = _numerical_error(exc)
            else:
                rec.update({new: getattr(q, old) for old, new in IDENTIFIED_OUTPUTS.items()})
                rec["mu_identified"] = q.parameters["mu"]
                rec["zeta_identified"] = q.parameters["zeta"]
                rec["error_identified"] = _model_error(q) or None
        out.append(rec)
    return out


def identified_model(rotor: Rotor, identified_csv: str | Path | None) -> tuple[Rotor, str] | None:
    """Return the rotor with a campaign's identified parameters and the source text.

    None without an ``identified.csv`` (or when it does not exist).  Parameters the campaign did
    not identify keep their configured values, which the text says.
    """
    if identified_csv is None or not Path(identified_csv).is_file():
        return None
    rows = read_csv(identified_csv)
    rot, values = identified_rotor(rotor, rows)
    parts = []
    for name in ("zeta", "mu_no_bearing", "mu_bearing"):
        v = values.get(name)
        parts.append(f"{name} {v['value']:.4g} ({v['method']})" if v else
                     f"{name} configured")
    return rot, "; ".join(parts)


def rotor_reference(campaign: CampaignConfig) -> tuple[Rotor, dict[str, Any]]:
    """Load a campaign's rotor and the provenance columns naming it (file, SHA-256, version)."""
    path = rotor_file(campaign)
    rotor = load_rotor(path)
    digest = sha256_of(path)
    return rotor, {"rotor": rotor.name, "rotor_file": str(campaign.data["rotor"]),
                   "rotor_sha256": digest, "software_version": __version__}


def predict_campaign(campaign_dir: str | Path, test_points: str | Path,
                     out_csv: str | Path, identified: str | Path | None = None) -> int:
    """Write ``predictions.csv`` for a campaign (atomically); return the number of rows.

    Parameters
    ----------
    campaign_dir : path
        The campaign folder (``campaign.yaml``: facility and rotor).
    test_points : path
        Its ``test_points.csv``.
    out_csv : path
        ``predictions.csv`` to write.
    identified : path, optional
        The campaign's ``identified.csv``: the ``*_identified*`` columns are filled with the
        model at those parameters (left empty without it).

    Raises
    ------
    ConfigError
        If ``campaign.yaml`` or the rotor it names is invalid (message names the file).
    InputError
        If ``test_points.csv`` cannot be read.
    """
    folder = Path(campaign_dir)
    campaign = load_campaign(folder)
    try:
        rotor, provenance = rotor_reference(campaign)
    except ConfigError as exc:
        raise ConfigError(f"{folder / 'campaign.yaml'}: key 'rotor': {exc}") from exc
    try:
        with open(test_points, newline="", encoding="utf8") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise InputError(f"{test_points}: cannot read ({exc.strerror})") from exc
    rows = [r for r in rows if (r.get("test") or "response") == "response"]
    result = predict_test_points(rotor, rows, campaign.data["facility"], provenance,
                                 identified_model(rotor, identified))
    write_csv(out_csv, COLUMNS, result)
    return len(result)
