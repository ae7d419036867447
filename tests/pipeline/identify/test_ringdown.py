"""ζ from bench ring-downs (smartrotor.pipeline.identify.ringdown).

References: the Student-t and normal intervals of a mean computed by hand; ring-downs of a
known ζ synthesised with noise (the moving block's bias corrected by its bootstrap).
"""

import math

import numpy as np
import pytest
from scipy import stats

from smartrotor import load_rotor
from smartrotor.pipeline.identify import (
    identify_zeta,
)
from smartrotor.pipeline.identify import ringdown as ringdown_mod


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
        b = ringdown_mod._bootstrap((flap, drive, fs), 20)
        assert b.std < 0.01                    # one estimate's spread: 0.005 over 30 records
        corrected.append(b.zeta - b.bias)
    assert np.mean(corrected) == pytest.approx(rd.zeta, rel=0.03)


def test_bench_zeta_does_not_depend_on_the_order_or_names_of_the_rows(tmp_path):
    """The bootstrap was seeded by the row's index: reordering the run sheet, or a failed
    ring-down row before it, moved ζ in its fourth digit (found by fuzzing).  Reference: the
    same records, the same estimate."""
    from smartrotor.records.store import write_record_h5
    from smartrotor.rig.signals import ringdown_signals
    from smartrotor.signal.damping import ringdown

    r = load_rotor("mach")
    fs = 10000.0
    t = np.arange(int(0.2 * fs)) / fs
    rd = ringdown_signals(r, t, voltage_rms=30, t_cut=0.03, rpm=0.0, environment="vacuum")
    rows = []
    for k in range(3):
        rng = np.random.default_rng(k)
        flap = np.radians(rd.flap_deg + 0.005 * np.ptp(rd.flap_deg) * rng.standard_normal(t.size))
        drive = rd.drive_s1_V + 0.01 * rng.standard_normal(t.size)
        write_record_h5(tmp_path / f"rd{k}.h5", {"flap": (flap, "rad"), "drive": (drive, "V")},
                        {"sample_rate_hz": fs})
        res = ringdown(flap, fs, drive=drive, n_bootstrap=0)
        rows.append({"run_id": f"rd{k}", "status": "ok", "rpm": 0, "zeta_moving_block": res.zeta,
                     "zeta_std_bootstrap": 0.001})
    out, _ = identify_zeta(rows, "c", records_dir=tmp_path, n_bootstrap=20)
    failed = {"run_id": "bad", "status": "failed", "rpm": 0, "error": "drive is never cut"}
    again, _ = identify_zeta([failed, *rows[::-1]], "c", records_dir=tmp_path, n_bootstrap=20)
    assert out["n"] == 3 and out["status"] == "ok"
    assert (again["value"], again["ci_low"], again["ci_high"]) == \
        (out["value"], out["ci_low"], out["ci_high"])


def test_truncated_calibrated_record_is_an_input_error_naming_it(tmp_path):
    """A truncated records/<run>.h5 was an h5py OSError traceback out of the identification."""
    from smartrotor.errors import InputError
    from smartrotor.pipeline.identify.ringdown import record_channels

    (tmp_path / "rd1.h5").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 40)
    with pytest.raises(InputError, match=r"rd1\.h5: not a readable calibrated record"):
        record_channels(tmp_path, "rd1")
