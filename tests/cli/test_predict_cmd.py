"""`smartrotor predict` and `smartrotor modes` on the command line (in process)."""

import json

from smartrotor.cli.main import main

KEYS = {"flap_amplitude_deg", "flap_phase_deg", "steady_thrust_per_blade_N",
        "root_vertical_shear_amplitude_N", "root_vertical_shear_phase_deg",
        "tip_twist_amplitude_deg", "converged"}


def test_predict_json_has_the_contract_keys(capsys):
    code = main(["predict", "--rotor", "mach", "--rpm", "2000", "--excitation-hz", "10",
                 "--voltage-rms", "95", "--ac-bias", "3", "--environment", "vacuum",
                 "--bearing", "yes", "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert KEYS <= set(data)
    assert data["parameters"]["bearing"] is True
    assert data["excitation_hz"] == 10


def test_predict_harmonic_and_switches(capsys):
    code = main(["predict", "--rotor", "froude", "--rpm", "900", "--harmonic", "1",
                 "--voltage-rms", "95", "--collective-deg", "6", "--coupling", "none",
                 "--flap-loads", "lift", "--mass-balanced", "--mu", "0", "--zeta", "0.2",
                 "--linkage-mil", "54", "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["excitation_hz"] == 15
    assert data["parameters"]["coupling"] == "none"
    assert data["parameters"]["mass_balanced"] is True


def test_predict_bad_input_is_one_line(capsys):
    code = main(["predict", "--rotor", "mach", "--rpm", "2000", "--excitation-hz", "-1",
                 "--voltage-rms", "95"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert "excitation frequency" in err and "\n" not in err


def test_modes_reports_actuator_frequencies(capsys):
    assert main(["modes", "--rotor", "mach", "--rpm", "2000", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["actuator_hz"]) == 4
    assert data["actuator_hz"] == sorted(data["actuator_hz"])
    assert data["blade_torsion_per_rev"][0] > data["blade_flap_per_rev"][0]
