"""ζ and μ from loaded ring-downs (smartrotor.pipeline.identify.loaded).

Reference: the virtual rig's configuration (μ) and eigenvalue (ζ) through its exact stick-slip
march.
"""

import csv
import datetime as dt
import math

import numpy as np
import pytest

from smartrotor import load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.condition import operating_point
from smartrotor.physics.coupled import assemble
from smartrotor.pipeline import identify as ident
from smartrotor.pipeline.identify import (
    COLUMNS,
    POINT_COLUMNS,
    analyse_loaded_ringdown,
    gather_identified,
    identified_values,
    identify_zeta,
    write_identified,
    write_identified_rotor,
)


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
                       duration=0.5, pulse=True) for rpm in (300, 450)]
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


@pytest.mark.slow
def test_a_loaded_ringdown_at_a_wrong_rpm_is_refused_or_never_ok(rig_campaign, tmp_path):
    """Found by fuzzing: rpm 7.5 (Hz written for 450 rpm) gave mu = 360, status ok.

    Reference: the rig's own 1/rev pulse (450 rpm) and the plausible range of a friction
    coefficient (MU_RANGE); the normal force goes with rpm^2.
    """
    from smartrotor.fileio import read_csv
    from smartrotor.pipeline.identify import MU_RANGE
    from smartrotor.pipeline.identify.loaded import identify_loaded_ringdowns
    from smartrotor.pipeline.ingest import process_run
    from smartrotor.records.campaign import read_runsheet

    raw, proc, _ = rig_campaign
    table = {r["run_id"]: r for r in read_csv(proc / "ringdowns.csv")}
    assert float(table["loaded-450"]["measured_rpm"]) == pytest.approx(450, rel=0.01)
    row = dict(next(r for r in read_runsheet(raw) if r["run_id"] == "loaded-450"), rpm=7.5)
    s = process_run(raw, "loaded-450", tmp_path / "x.h5", tmp_path / "x.json", row=row)
    assert s["status"] == "failed" and "rpm_mismatch" in {f["code"] for f in s["quality_flags"]}
    # without a pulse to check it (measured_rpm blank), mu is never passed as ok
    rows = [dict(r, rpm=str(float(r["rpm"]) / 60), measured_rpm="") for r in table.values()]
    out, _ = identify_loaded_ringdowns(load_rotor("froude"), rows, "hover_stand", "rig",
                                       proc / "records")
    mu = next(r for r in out if r["parameter"] == "mu_no_bearing")
    assert mu["value"] > MU_RANGE[1] and mu["status"] == "at_bound" and not mu["identifiable"]
    assert "plausible range" in mu["reason"]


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
