"""Fixtures shared by the whole suite: the bundled rotor configurations, a small campaign.

A Rotor is immutable (read-only mappings) and ``load_rotor`` is memoised on the file text, so one
object per session is safe to share between tests.
"""

import pytest

from smartrotor.config import load_rotor
from smartrotor.rig.sensors import make_campaign


@pytest.fixture(scope="session")
def froude():
    return load_rotor("froude")


@pytest.fixture(scope="session")
def mach():
    return load_rotor("mach")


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
