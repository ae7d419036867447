"""In-process tests of ``smartrotor modes`` (reference: the paper's C4/C5 for the Froude rotor)."""

from __future__ import annotations

import json

from smartrotor.cli.main import main


def test_modes_json_froude_900rpm(capsys):
    assert main(["modes", "--rotor", "froude", "--rpm", "900", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    flap, tors = out["blade_flap_per_rev"], out["blade_torsion_per_rev"]
    assert len(flap) == 4 and len(tors) == 2
    assert flap == sorted(flap) and tors == sorted(tors)
    assert abs(tors[0] - 5.4) / 5.4 < 0.03          # C4
    assert 2.7 <= flap[1] <= 3.3                      # C5
    assert abs(out["blade_torsion_hz"][0] - tors[0] * 15.0) < 1e-9


def test_modes_text_at_zero_rpm(capsys):
    assert main(["modes", "--rotor", "mach", "--rpm", "0"]) == 0
    text = capsys.readouterr().out
    assert "blade_flap_hz" in text and "blade_flap_per_rev" in text


def test_negative_rpm_is_a_clear_error(capsys):
    assert main(["modes", "--rotor", "froude", "--rpm", "-10"]) == 2
    err = capsys.readouterr().err
    assert "--rpm must be >= 0" in err and "Traceback" not in err
