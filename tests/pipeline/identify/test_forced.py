"""μ from forced responses (smartrotor.pipeline.identify.forced).

References: flap amplitudes produced by the model itself at a known μ (the fit must return it
and its interval hold it); an independent finite difference of two cold predictions for the
slope.
"""

import math

import numpy as np
import pytest

from smartrotor import predict
from smartrotor.physics.condition import operating_point
from smartrotor.physics.coupled import assemble
from smartrotor.physics.model import ModelCache
from smartrotor.pipeline import identify as ident
from smartrotor.pipeline.identify import (
    amplitude_and_slope,
    identify_mu,
)


def _rows(rotor, points, mu, scale=1.0, noise=0.0, seed=0, **common):
    """Test-point rows whose flap amplitudes are the model's at ``mu`` (x scale, + noise)."""
    rng = np.random.default_rng(seed)
    rows = []
    for i, kw in enumerate(points):
        kw = {**common, **kw}
        p = predict(rotor, mu=mu, cache=ModelCache(), **kw)
        amp = p.flap_amplitude_deg * scale * (1 + noise * rng.standard_normal())
        rows.append({"run_id": f"p{i}", "status": "ok", "rpm": kw["rpm"],
                     "excitation_hz": kw["excitation_hz"], "voltage_rms": kw["voltage_rms"],
                     "ac_bias": kw.get("ac_bias", 1), "bearing": str(kw.get("bearing", False)),
                     "flap_amplitude_deg": amp})
    return rows

def test_mu_is_recovered_from_model_amplitudes(froude):
    truth = 0.08                       # not the configured 0.10: the search must move
    rows = _rows(froude, [dict(rpm=900, excitation_hz=15), dict(rpm=900, excitation_hz=30),
                          dict(rpm=600, excitation_hz=15)], truth, scale=1.001, voltage_rms=95)
    rows.append({"run_id": "zero", "status": "ok", "rpm": 0, "excitation_hz": 15,
                 "voltage_rms": 95, "flap_amplitude_deg": 9.6})
    (out,) = identify_mu(froude, rows, "hover_stand", "c")
    assert out["parameter"] == "mu_no_bearing" and out["method"] == "forced_response_profile"
    assert out["n"] == 3 and "zero: 0 rpm" in out["details"]       # no friction at 0 rpm
    # amplitudes 0.1 % high bias mu by about -1 % (d ln A / d ln mu ~ -0.1)
    assert out["value"] == pytest.approx(truth, rel=0.015)
    assert out["status"] == "ok" and out["identifiable"] is True
    assert out["ci_low"] <= truth <= out["ci_high"]

def test_amplitude_and_slope_against_two_cold_predictions(froude):
    # reference: central difference of two independent predictions (own caches, own meshes)
    kw = dict(rpm=900, excitation_hz=15, voltage_rms=95)
    cond, _ = operating_point(froude, **kw)
    model = assemble(froude, cond)
    amp, slope, sol = amplitude_and_slope(model, 0.06)
    h = 0.01
    up = predict(froude, mu=0.06 * (1 + h), cache=ModelCache(), **kw).flap_amplitude_deg
    down = predict(froude, mu=0.06 * (1 - h), cache=ModelCache(), **kw).flap_amplitude_deg
    mid = predict(froude, mu=0.06, cache=ModelCache(), **kw).flap_amplitude_deg
    assert math.degrees(amp) == pytest.approx(mid, rel=1e-6)
    assert math.degrees(slope) == pytest.approx((up - down) / (2 * h * 0.06), rel=0.03)
    assert sol.mesh.n_elements == predict(froude, mu=0.06, cache=ModelCache(),
                                          **kw).time_elements

def test_profile_interval_holds_the_truth_and_opens_when_data_say_little(froude, mach):
    # Mach in vacuum with the bearing: 2000 rpm points carry mu (d ln A/d ln mu ~ -0.13)
    pts = [dict(rpm=rpm, excitation_hz=hz) for rpm in (1500, 2000) for hz in (10, 20, 33.3)]
    rows = _rows(mach, pts, 0.05, noise=0.003, seed=4, voltage_rms=95, ac_bias=3,
                 environment="vacuum", bearing=True)
    (out,) = identify_mu(mach, rows, "vacuum_chamber", "c")
    assert out["parameter"] == "mu_bearing" and out["n"] >= 4
    assert out["ci_low"] < 0.05 < out["ci_high"]
    assert out["value"] == pytest.approx(0.05, rel=0.05)
    # weakly sensitive points (|d ln A/d ln mu| just above the 0.02 threshold) with 3 % noise:
    # the profile stays below its critical value down to the end of the search range
    rows = _rows(froude, [dict(rpm=900, excitation_hz=hz) for hz in (15, 20, 25)], 0.05,
                 noise=0.03, seed=1, voltage_rms=95)
    (out,) = identify_mu(froude, rows, "hover_stand", "c")
    assert out["status"] == "not_identifiable" and out["identifiable"] is False
    assert "does not close" in out["reason"]

def test_insensitive_only_campaign_is_not_identifiable(mach):
    # 500 rpm in vacuum: the centrifugal load is a sixteenth of 2000 rpm's, d ln A/d ln mu ~ 0
    rows = _rows(mach, [dict(rpm=500, excitation_hz=hz) for hz in (10, 20, 30)], 0.05,
                 voltage_rms=95, ac_bias=3, environment="vacuum", bearing=True)
    (out,) = identify_mu(mach, rows, "vacuum_chamber", "c")
    assert out["status"] == "not_identifiable" and out["identifiable"] is False
    assert math.isnan(out["value"]) and out["n"] == 0
    assert "insensitive" in out["reason"] and "p0: insensitive" in out["details"]

def test_campaign_with_points_at_rest_only_is_not_identifiable(mach):
    # 0 rpm only: measured amplitudes, but no centrifugal load on the hinge, so no friction and
    # d ln A/d ln mu = 0 exactly: the data say nothing on mu (not "no data")
    rows = [{"run_id": f"z{i}", "status": "ok", "rpm": 0, "excitation_hz": hz, "voltage_rms": 95,
             "ac_bias": 3, "bearing": "true", "flap_amplitude_deg": 3.0}
            for i, hz in enumerate((10, 20))]
    rows.append({"run_id": "bad", "status": "failed", "rpm": 1000, "excitation_hz": 10,
                 "voltage_rms": 95, "ac_bias": 3, "bearing": "true", "error": "clipped"})
    (out,) = identify_mu(mach, rows, "vacuum_chamber", "c")
    assert out["status"] == "not_identifiable" and out["identifiable"] is False
    assert math.isnan(out["value"]) and out["n"] == 0
    assert "insensitive" in out["reason"] and "0 rpm" in out["reason"]
    assert "z0: 0 rpm" in out["details"] and "bad: record failed" in out["details"]

def test_unusable_points_never_enter_the_fit(froude):
    rows = _rows(froude, [dict(rpm=900, excitation_hz=15), dict(rpm=900, excitation_hz=30)],
                 0.05, voltage_rms=95)
    rows[0]["usable_for_identification"] = "false"
    rows[0]["exclusion_reason"] = "Hall channel clipped"
    rows[1]["status"] = "failed"
    rows[1]["error"] = "too_few_revolutions"
    (out,) = identify_mu(froude, rows, "hover_stand", "c")
    assert out["status"] == "no_data" and out["n"] == 0 and math.isnan(out["value"])
    assert "p0: flagged unusable for identification: Hall channel clipped" in out["details"] \
        or "flagged unusable" in out["reason"]
    groups = ident.group_points(froude, rows, "hover_stand")
    (points,) = groups.values()
    assert "Hall channel clipped" in points[0].exclusion
    assert "too_few_revolutions" in points[1].exclusion

def test_fit_at_the_end_of_the_search_range_says_so(froude):
    # amplitudes 5 % above the frictionless model: no friction coefficient can give them
    rows = _rows(froude, [dict(rpm=900, excitation_hz=15), dict(rpm=900, excitation_hz=45)],
                 0.0, scale=1.05, voltage_rms=95)
    (out,) = identify_mu(froude, rows, "hover_stand", "c")
    assert out["status"] == "at_bound" and out["identifiable"] is False
    assert out["value"] == pytest.approx(ident.MU_RANGE[0])
    assert "end of the search range" in out["reason"]
