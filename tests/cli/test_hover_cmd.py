"""In-process tests of ``smartrotor hover`` (reference: the paper's C3, 6 lb per blade)."""

from __future__ import annotations

import json

from smartrotor.cli.main import main


def test_hover_json_froude_c3(capsys):
    assert main(["hover", "--rotor", "froude", "--rpm", "900", "--collective-deg", "6",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert abs(out["steady_thrust_per_blade_N"] - 26.68) / 26.68 < 0.10
    assert 0.0 < out["inflow_ratio"] < 0.1
    assert out["steady_tip_flap_deflection_mm"] > 0
    assert out["converged"] is True


def test_hover_in_vacuum_has_almost_no_thrust(capsys):
    assert main(["hover", "--rotor", "mach", "--rpm", "2000", "--collective-deg", "6",
                 "--environment", "vacuum", "--pressure-mbar", "3", "--json"]) == 0
    vac = json.loads(capsys.readouterr().out)
    assert main(["hover", "--rotor", "mach", "--rpm", "2000", "--collective-deg", "6",
                 "--json"]) == 0
    air = json.loads(capsys.readouterr().out)
    ratio = vac["steady_thrust_per_blade_N"] / air["steady_thrust_per_blade_N"]
    # thrust ~ rho^(1/2..1): the density ratio is 3.565e-3/1.225 = 2.9e-3
    assert 2.9e-3 < ratio < 0.06


def test_bad_collective_and_rpm_are_clear_errors(capsys):
    assert main(["hover", "--rotor", "froude", "--rpm", "900", "--collective-deg", "35"]) == 2
    assert "--collective-deg must lie within +-30" in capsys.readouterr().err
    assert main(["hover", "--rotor", "froude", "--rpm", "-900", "--collective-deg", "6"]) == 2
    assert "--rpm must be >= 0" in capsys.readouterr().err
    assert main(["hover", "--rotor", "froude", "--rpm", "0", "--collective-deg", "6"]) == 2
    assert "> 0 for hover" in capsys.readouterr().err
