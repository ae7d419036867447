"""Identification of ζ and μ (smartrotor.pipeline.identify).

References: the Student-t and normal intervals of a mean computed by hand; for μ, flap
amplitudes produced by the model itself at a known μ (the fit must return it and its interval
hold it), an independent finite difference of two cold predictions for the slope; for the
loaded ring-downs, the virtual rig's configuration (μ) and eigenvalue (ζ) through its exact
stick-slip march; the end-to-end test runs a whole rig campaign through the measurement side.
"""

import csv
import datetime as dt
import math

import numpy as np
import pytest
from scipy import stats

from smartrotor import load_rotor, predict
from smartrotor.errors import InputError
from smartrotor.physics.condition import operating_point
from smartrotor.physics.coupled import assemble
from smartrotor.physics.model import ModelCache
from smartrotor.pipeline import identify as ident
from smartrotor.pipeline.identify import (
    COLUMNS,
    POINT_COLUMNS,
    amplitude_and_slope,
    analyse_loaded_ringdown,
    gather_identified,
    identified_values,
    identify_mu,
    identify_zeta,
    write_identified,
    write_identified_rotor,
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


# --- ζ from bench ring-downs ----------------------------------------------------------------

def test_zeta_interval_uses_the_repeats_only_when_they_scatter_more_than_the_estimator():
    z = [0.19, 0.2, 0.21]
    rows = [{"run_id": f"r{i}", "status": "ok", "rpm": 0, "zeta_moving_block": v,
             "zeta_std_bootstrap": 0.001, "zeta_cross_check": v + 0.01} for i, v in enumerate(z)]
    rows += [{"run_id": "bad", "status": "failed", "rpm": 0, "error": "clipped"},
             {"run_id": "loaded", "status": "ok", "rpm": 600, "zeta_moving_block": 0.3}]
    out, points = identify_zeta(rows, "c")
    # spread 0.01 >> bootstrap 0.001: the repeats differ by more than their noise -> Student t
    n, s = 3, np.std(z, ddof=1)
    half = stats.t.ppf(0.975, 2) * math.hypot(s / math.sqrt(n), 0.001 / math.sqrt(100 * n))
    assert out["value"] == pytest.approx(0.2) and out["n"] == 3 and out["status"] == "ok"
    assert out["ci_low"] == pytest.approx(0.2 - half) and out["ci_high"] == pytest.approx(
        0.2 + half)
    assert "matrix-pencil cross-check mean 0.21" in out["details"]
    assert [p["run_id"] for p in points] == ["r0", "r1", "r2", "bad"]     # loaded: elsewhere
    assert points[3]["used"] is False and "clipped" in points[3]["exclusion"]
    # bootstrap spread 0.02 > spread 0.01: the estimator's own, normal quantile
    for r in rows[:3]:
        r["zeta_std_bootstrap"] = 0.02
    out, _ = identify_zeta(rows, "c")
    half = stats.norm.ppf(0.975) * math.hypot(0.02 / math.sqrt(3), 0.02 / math.sqrt(300))
    assert out["ci_high"] - out["value"] == pytest.approx(half)
    none, _ = identify_zeta([{"run_id": "x", "status": "failed", "rpm": 0}], "c")
    assert none["status"] == "no_data" and math.isnan(none["value"])


def test_heavily_damped_bench_ringdowns_are_not_thrown_by_the_noise_crossings():
    # reference: the rig's bench eigenvalue, Mach rotor at a modal zeta of 0.3 (263.9 Hz, 20 kHz,
    # 0.5 % noise): the decay is above ten times the noise for barely one period, and with the
    # zero crossings of the whole window (noise included) these seeds gave 314-331 Hz and
    # zeta 0.24-0.26.  One record's zeta scatters by 0.005 (30 records): 6 % is 3.5 sigma
    from smartrotor.rig.signals import ringdown_signals
    from smartrotor.signal.damping import ringdown

    r = load_rotor("mach").with_values(**{"damping.actuator_modal_damping": 0.3})
    fs = 20000.0
    t = np.arange(int(0.1 * fs)) / fs
    rd = ringdown_signals(r, t, voltage_rms=30, t_cut=0.03, rpm=0.0, environment="vacuum")
    corrected = []
    for seed in (100, 105, 111):
        rng = np.random.default_rng(seed)
        flap = np.radians(rd.flap_deg
                          + 0.005 * np.ptp(rd.flap_deg) * rng.standard_normal(t.size))
        drive = rd.drive_s1_V + 0.01 * rng.standard_normal(t.size)
        res = ringdown(flap, fs, drive=drive, n_bootstrap=0)
        assert res.frequency_hz == pytest.approx(rd.frequency_hz, rel=0.01)
        assert res.zeta == pytest.approx(rd.zeta, rel=0.06)
        b = ident._bootstrap((flap, drive, fs), 20, seed)
        assert b.std < 0.01                    # one estimate's spread: 0.005 over 30 records
        corrected.append(b.zeta - b.bias)
    assert np.mean(corrected) == pytest.approx(rd.zeta, rel=0.03)


# --- μ from forced responses ----------------------------------------------------------------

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


# --- ζ and μ from loaded ring-downs ---------------------------------------------------------

@pytest.mark.parametrize("rotor, rpm, env, bearing, fs", [
    ("froude", 450, "hover", None, 5000.0),
    ("mach", 1000, "vacuum", True, 10000.0),
    ("mach", 500, "vacuum", False, 10000.0),
])
def test_loaded_ringdown_gives_the_rigs_mu_and_zeta(rotor, rpm, env, bearing, fs):
    # reference: the virtual rig's hinge friction coefficient (its configuration) and the
    # eigen-zeta of its decaying mode, through its exact stick-slip march, with sensor noise
    from smartrotor.rig.signals import ringdown_signals

    r = load_rotor(rotor)
    t = np.arange(int(0.4 * fs)) / fs
    rd = ringdown_signals(r, t, voltage_rms=95, t_cut=0.1, rpm=rpm, environment=env,
                          bearing=bearing)
    rng = np.random.default_rng(3)
    noise = 0.002 * np.ptp(rd.flap_deg)                      # [deg]
    flap = np.radians(rd.flap_deg + noise * rng.standard_normal(t.size))
    drive = rd.drive_s1_V + 0.2 * rng.standard_normal(t.size)
    row = {"run_id": "rd", "status": "ok", "rpm": rpm, "bearing": str(bool(bearing))}
    facility = "hover_stand" if env == "hover" else "vacuum_chamber"
    out = analyse_loaded_ringdown(r, row, facility, (flap, drive, fs))
    assert not out.exclusion, out.exclusion
    assert out.mu == pytest.approx(rd.mu, rel=0.10)                     # Done-when: 10 %
    assert out.zeta_decay == pytest.approx(rd.zeta, rel=0.05)           # Done-when: 5 %
    assert out.zeta_model == pytest.approx(r.damping.actuator_modal_damping, rel=0.05)
    assert abs(out.mu - rd.mu) < 1.96 * out.mu_std * 1.5
    assert out.half_cycles >= 3


def test_loaded_ringdown_with_too_few_cycles_says_so():
    from smartrotor.rig.signals import ringdown_signals

    r = load_rotor("mach")
    fs = 10000.0
    t = np.arange(int(0.3 * fs)) / fs
    # 2000 rpm with the bearing: the flap sticks after one swing
    rd = ringdown_signals(r, t, voltage_rms=95, t_cut=0.1, rpm=2000, environment="vacuum",
                          bearing=True)
    flap = np.radians(rd.flap_deg + 0.01 * np.random.default_rng(0).standard_normal(t.size))
    row = {"run_id": "rd", "status": "ok", "rpm": 2000, "bearing": "true"}
    out = analyse_loaded_ringdown(r, row, "vacuum_chamber", (flap, rd.drive_s1_V, fs))
    assert "too few cycles" in out.exclusion
    rows, points = ident.identify_loaded_ringdowns(r, [row], "vacuum_chamber", "c", None)
    mu_row = next(x for x in rows if x["parameter"] == "mu_bearing")
    assert mu_row["status"] == "no_data" and "not found" in mu_row["reason"]
    assert points[0]["used"] is False


def test_loaded_ringdown_held_from_the_cut_says_the_flap_does_not_swing():
    # Mach hover, 1000 rpm with the bearing at mu 0.1, zeta 0.3: the friction holds the flap
    # from the cut on (the rig's march); the record was reported as a frequency of -6e-06 Hz
    # "too close to Nyquist for moving-block"
    from smartrotor.rig.signals import ringdown_signals

    r = load_rotor("mach").with_values(**{"friction.mu_bearing": 0.1,
                                          "damping.actuator_modal_damping": 0.3})
    fs = 10000.0
    t = np.arange(int(0.4 * fs)) / fs
    rd = ringdown_signals(r, t, voltage_rms=95, t_cut=0.1, rpm=1000, environment="hover",
                          bearing=True)
    rng = np.random.default_rng(0)
    flap = np.radians(rd.flap_deg + 0.005 * np.ptp(rd.flap_deg) * rng.standard_normal(t.size))
    drive = rd.drive_s1_V + 0.01 * rng.standard_normal(t.size)
    row = {"run_id": "rd", "status": "ok", "rpm": 1000, "bearing": "true"}
    out = analyse_loaded_ringdown(r, row, "hover_stand", (flap, drive, fs))
    assert out.exclusion.startswith("too few cycles")
    assert "no oscillation after the drive is cut" in out.exclusion
    assert "Nyquist" not in out.exclusion and math.isnan(out.mu)


# --- tables, the identified model, the rotor file ---------------------------------------------

def _identified_rows():
    return [
        {"campaign": "c", "parameter": "zeta", "value": 0.197, "ci_low": 0.19, "ci_high": 0.204,
         "method": "bench_ringdown_moving_block", "n": 3, "status": "ok", "identifiable": True},
        {"campaign": "c", "parameter": "zeta", "value": 0.1995, "ci_low": 0.1976,
         "ci_high": 0.2014, "method": "loaded_ringdown_coulomb", "n": 4, "status": "ok",
         "identifiable": True},
        {"campaign": "c", "parameter": "mu_no_bearing", "value": 0.0507, "ci_low": 0.0494,
         "ci_high": 0.052, "method": "forced_response_profile", "n": 5, "status": "ok",
         "identifiable": True},
        {"campaign": "c", "parameter": "mu_bearing", "value": 0.9, "ci_low": 0.0,
         "ci_high": 1.0, "method": "forced_response_profile", "n": 2,
         "status": "not_identifiable", "identifiable": False},
    ]


def test_identified_values_take_the_narrowest_interval():
    values = identified_values(_identified_rows())
    assert values["zeta"]["value"] == 0.1995
    assert values["zeta"]["method"] == "loaded_ringdown_coulomb"
    assert values["mu_no_bearing"]["value"] == 0.0507
    assert "mu_bearing" not in values                      # not identifiable: configured


def test_identified_rotor_file_loads_with_source_identified(tmp_path, froude):
    out = write_identified_rotor(froude.source_file, _identified_rows(), tmp_path / "id.yaml",
                                 "camp-x", dt.date(2024, 5, 17))
    rotor = load_rotor(out)
    assert rotor.damping.actuator_modal_damping == pytest.approx(0.1995)
    assert rotor.friction.mu_no_bearing == pytest.approx(0.0507)
    assert rotor.friction.mu_bearing == froude.friction.mu_bearing
    prov = rotor.provenance["friction.mu_no_bearing"]
    assert prov.source == "identified"
    assert "camp-x" in prov.note and "2024-05-17" in prov.note
    assert rotor.provenance["friction.mu_bearing"].source == "paper"
    assert rotor.flap == froude.flap and rotor.bender == froude.bender
    with pytest.raises(InputError, match="no parameter identified"):
        write_identified_rotor(froude.source_file, _identified_rows()[3:], tmp_path / "n.yaml",
                               "camp-x")
    assert not (tmp_path / "n.yaml").exists()


def test_tables_are_written_and_gathered(tmp_path):
    a = tmp_path / "a" / "identified.csv"
    write_identified(_identified_rows(), a)
    gathered = tmp_path / "identified_parameters.csv"
    rows = gather_identified([a, tmp_path / "gone" / "identified.csv"], gathered)
    assert len(rows) == 5 and rows[-1]["status"] == "failed"
    assert rows[-1]["campaign"] == "gone" and "no such file" in rows[-1]["reason"]
    with open(gathered, newline="", encoding="utf8") as handle:
        table = list(csv.DictReader(handle))
    assert list(table[0]) == COLUMNS
    assert table[1]["method"] == "loaded_ringdown_coulomb"


# --- the whole campaign ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def rig_campaign(tmp_path_factory):
    """A rig campaign: 900 rpm responses, bench and loaded ring-downs (hover stand, 5 kHz)."""
    from smartrotor.pipeline.ingest import aggregate_campaign, process_run
    from smartrotor.records.campaign import read_runsheet
    from smartrotor.rig.campaign import make_rig_campaign

    root = tmp_path_factory.mktemp("ident")
    raw, proc = root / "raw" / "rig-loaded", root / "processed" / "rig-loaded"
    responses = [dict(run_id=f"r{n}", file=f"records/r{n}.csv", series="f900", rpm=900,
                      excitation_hz=15.0 * n, voltage_rms=95) for n in (1, 2, 3)]
    ringdowns = [dict(run_id=f"bench-{k}", file=f"records/b{k}.tdms", series="bench",
                      voltage_rms=30, t_cut=0.2) for k in (1, 2)]
    ringdowns += [dict(run_id=f"loaded-{rpm}", file=f"records/l{rpm}.lvm",
                       series=f"loaded-{rpm}", voltage_rms=95, t_cut=0.2, rpm=rpm,
                       duration=0.5) for rpm in (300, 450)]
    make_rig_campaign(raw, "froude", responses, ringdowns, fs=5000.0, duration=1.0, seed=5)
    for row in read_runsheet(raw):
        rid = row["run_id"]
        s = process_run(raw, rid, proc / "records" / f"{rid}.h5",
                        proc / "records" / f"{rid}.json", row=row)
        assert s["status"] == "ok", s["error"]
    aggregate_campaign(raw, proc / "records", proc / "test_points.csv", proc / "ringdowns.csv")
    rows = ident.identify_campaign(raw, proc)
    return raw, proc, rows


@pytest.mark.slow
def test_campaign_identification_end_to_end(rig_campaign):
    # the rig's truth: mu_no_bearing of config/rotors/froude.yaml, modal zeta 0.2
    truth = load_rotor("froude").friction.mu_no_bearing
    raw, proc, rows = rig_campaign
    by = {(r["parameter"], r["method"]): r for r in rows}
    zeta = by[("zeta", "bench_ringdown_moving_block")]
    mu = by[("mu_no_bearing", "forced_response_profile")]
    mu_rd = by[("mu_no_bearing", "loaded_ringdown_coulomb")]
    zeta_rd = by[("zeta", "loaded_ringdown_coulomb")]
    assert zeta["value"] == pytest.approx(0.2, rel=0.03) and zeta["ci_low"] < 0.2 < zeta["ci_high"]
    assert mu["value"] == pytest.approx(truth, rel=0.05) and mu["ci_low"] < truth < mu["ci_high"]
    assert mu_rd["value"] == pytest.approx(truth, rel=0.10)
    assert mu_rd["ci_low"] < truth < mu_rd["ci_high"]
    assert zeta_rd["value"] == pytest.approx(0.2, rel=0.05)
    assert {r["status"] for r in rows} == {"ok"}
    with open(proc / "identified.csv", newline="", encoding="utf8") as handle:
        assert list(next(csv.DictReader(handle))) == COLUMNS
    with open(proc / "identification_points.csv", newline="", encoding="utf8") as handle:
        points = list(csv.DictReader(handle))
    assert list(points[0]) == POINT_COLUMNS
    responses = [p for p in points if p["kind"] == "response"]
    assert len(responses) == 3 and all(p["dlnA_dlnmu"] for p in responses)
    loaded = [p for p in points if p["kind"] == "loaded_ringdown"]
    assert [p["run_id"] for p in loaded] == ["loaded-300", "loaded-450"]
    assert all(p["used"] == "true" and float(p["mu"]) > 0 for p in loaded)


def test_zeta_interval_reaching_zero_is_not_identified():
    # three "ok" ring-downs that scatter across zero (one of them not a decay): the interval
    # [-0.15, 0.41] was reported as ok and identifiable (session 11)
    rows = [{"run_id": f"r{i}", "status": "ok", "rpm": 0, "zeta_moving_block": v,
             "zeta_std_bootstrap": 0.001} for i, v in enumerate([0.19, 0.2, -0.01])]
    out, _ = identify_zeta(rows, "c")
    assert out["ci_low"] < 0 < out["ci_high"]
    assert out["status"] == "not_identifiable" and out["identifiable"] is False
    assert "reaches zeta <= 0" in out["reason"]


def test_points_without_drive_are_excluded_from_the_mu_fit(froude):
    # a response row at voltage_rms 0 made amplitude_and_slope divide by a zero amplitude
    rows = [{"run_id": "p0", "status": "ok", "rpm": 900, "excitation_hz": 30,
             "voltage_rms": 0, "flap_amplitude_deg": 0.01, "collective_deg": 0},
            {"run_id": "p1", "status": "ok", "rpm": 900, "excitation_hz": 30,
             "voltage_rms": 95, "flap_amplitude_deg": 4.0, "collective_deg": 0}]
    points = ident.select_points(froude, rows, "hover_stand")
    assert "no drive" in points[0].exclusion and not points[1].exclusion
    model = assemble(froude, operating_point(froude, 900, excitation_hz=30, voltage_rms=0)[0])
    amp, slope, _ = ident.amplitude_and_slope(model, 0.1)
    assert amp == 0.0 and slope == 0.0


def test_identify_campaign_refuses_a_rotor_file_outside_the_campaign(campaign, tmp_path):
    # the pipeline and `check` refused it; the identification (and its command) fitted with it
    from smartrotor.config import resolve_rotor_path
    from smartrotor.errors import ConfigError
    from smartrotor.pipeline.identify import identify_campaign

    outside = tmp_path / "rotor.yaml"
    outside.write_text(resolve_rotor_path("froude").read_text())
    text = (campaign / "campaign.yaml").read_text()
    start = text.index("rotor: ")
    end = text.index("\n", start)
    (campaign / "campaign.yaml").write_text(text[:start] + f"rotor: {outside}" + text[end:])
    with pytest.raises(ConfigError, match="rotor"):
        identify_campaign(campaign, tmp_path / "processed")
