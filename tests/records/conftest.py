"""A small synthetic campaign (sensor model of smartrotor.records.synthetic) as a fixture."""

import pytest

from smartrotor.records.synthetic import make_campaign

RESPONSES = [
    dict(run_id="r900-4rev", file="records/a.tdms", series="f", rpm=900, excitation_hz=60.0,
         voltage_rms=95.0),
    dict(run_id="r900-1rev", file="records/b.lvm", series="f", rpm=900, excitation_hz=15.0,
         voltage_rms=95.0),
    dict(run_id="r2000-10hz", file="records/c.csv", series="v", rpm=2000, excitation_hz=10.0,
         voltage_rms=95.0),
]
RINGDOWNS = [dict(run_id="rd1", file="records/rd1.csv", series="rd", zeta=0.2, fn_hz=70.0),
             dict(run_id="rd2", file="records/rd2.tdms", series="rd", zeta=0.2, fn_hz=70.0)]


@pytest.fixture
def campaign(tmp_path):
    """Path of a fresh synthetic campaign folder (3 responses, 2 ring-downs)."""
    folder = tmp_path / "raw" / "camp"
    make_campaign(folder, RESPONSES, RINGDOWNS, fs=1000.0, duration=2.0, seed=3)
    return folder
