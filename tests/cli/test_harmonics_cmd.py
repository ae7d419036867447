"""`smartrotor harmonics` on a bare record with known n/rev content."""

import json

import numpy as np
import pytest

from smartrotor.cli.main import main
from smartrotor.records.writers import write_tdms


def test_harmonics_json(tmp_path, capsys):
    fs, f = 4000.0, 900 / 60.0
    t = np.arange(int(20.4 / f * fs)) / fs
    psi = 2 * np.pi * f * t
    y = 0.8 * np.cos(3 * psi + np.radians(45.0)) + 0.1 * np.cos(psi)
    pulse = np.where((psi % (2 * np.pi)) < 0.2, 5.0, 0.0)
    path = tmp_path / "h.tdms"
    write_tdms(path, {"Hall": y, "Pulse": pulse}, fs, {"Hall": "V", "Pulse": "V"})
    assert main(["harmonics", str(path), "--channel", "Hall", "--pulse-channel", "Pulse",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["rpm"] == pytest.approx(900.0, rel=1e-3)
    h = {d["n"]: d for d in out["harmonics"]}
    assert sorted(h) == list(range(1, 11))
    assert h[3]["amplitude"] == pytest.approx(0.8, rel=0.01)
    assert h[3]["phase_deg"] == pytest.approx(45.0, abs=1.0)
    assert h[1]["amplitude"] == pytest.approx(0.1, rel=0.02)
    assert out["unit"] == "V"


def test_harmonics_no_pulse(tmp_path, capsys):
    path = tmp_path / "h.tdms"
    write_tdms(path, {"Hall": np.zeros(100), "Pulse": np.zeros(100)}, 1000.0)
    assert main(["harmonics", str(path), "--channel", "Hall", "--pulse-channel", "Pulse"]) == 2
    assert "pulse" in capsys.readouterr().err
