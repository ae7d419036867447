"""Tests of ``smartrotor bender`` (in-process).

References: the eq. 15 relation flap amplitude = stroke / arm, block force = stroke x tip
stiffness, the paper's depoling limit (sec. V.C), the ac-bias gain (N + 1)/2 derived in
docs/bender.md.
"""

from __future__ import annotations

import json
import math

import pytest

from smartrotor.cli.main import main


def run_json(capsys, *args):
    assert main(["bender", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("rotor", ["froude", "mach"])
def test_bender_command_outputs(capsys, rotor):
    out = run_json(capsys, "--rotor", rotor, "--voltage-rms", "95", "--ac-bias", "1")
    for key in ("free_tip_deflection_mil", "block_force_N", "flap_static_amplitude_deg",
                "first_mode_hz", "peak_field_against_polarization_V_per_m",
                "peak_field_against_polarization_V_per_mil"):
        assert math.isfinite(out[key]) and out[key] > 0
    assert out["flap_static_amplitude_deg"] == pytest.approx(
        math.degrees(out["free_tip_deflection_mil"] / out["linkage_arm_mil"]))
    assert out["block_force_N"] == pytest.approx(
        out["free_tip_deflection_mil"] * 2.54e-5 * out["tip_stiffness_N_per_m"])
    assert out["peak_field_against_polarization_V_per_mil"] == pytest.approx(
        95 * math.sqrt(2) / 7.5)


def test_ac_bias_doubles_and_text_output(capsys):
    one = run_json(capsys, "--rotor", "mach", "--ac-bias", "1")
    three = run_json(capsys, "--rotor", "mach", "--ac-bias", "3")
    assert three["free_tip_deflection_mil"] == pytest.approx(2 * one["free_tip_deflection_mil"])
    assert three["peak_field_against_polarization_V_per_mil"] == pytest.approx(
        one["peak_field_against_polarization_V_per_mil"])
    assert main(["bender", "--rotor", "froude"]) == 0
    assert "block_force_N" in capsys.readouterr().out


def test_depoling_drive_refused(capsys):
    assert main(["bender", "--rotor", "mach", "--voltage-rms", "105"]) == 2
    err = capsys.readouterr().err
    assert "depoling" in err and "Traceback" not in err


def test_bad_ac_bias_refused(capsys):
    assert main(["bender", "--rotor", "froude", "--ac-bias", "0.5"]) == 2
    assert "ac-bias" in capsys.readouterr().err
