"""Bad values of the subcommands' arguments: one line naming the flag, exit 2, no traceback.

Reference: each value below was once a traceback (OverflowError, ZeroDivisionError, a 1 EiB
MemoryError) or a number printed as valid that the model cannot give (``None`` coefficients,
a 469 deg static flap amplitude at ac bias 100).
"""

from __future__ import annotations

import pytest

from smartrotor.cli.main import main

CASES = [
    (["modes", "--rotor", "froude", "--rpm", "1e308"], "--rpm 1e+308 gives a hover tip Mach"),
    (["modes", "--rotor", "froude", "--rpm", "1e-300"], "--rpm must be 0 (a rotor at rest)"),
    (["modes", "--rotor", "froude", "--rpm", "900", "--elements", "100000000"],
     "--elements must be at most 200"),
    (["hover", "--rotor", "froude", "--rpm", "1e-300", "--collective-deg", "6"],
     "--rpm must be 0 (a rotor at rest)"),
    (["hover", "--rotor", "froude", "--rpm", "1e308", "--collective-deg", "6"],
     "--rpm 1e+308 gives a hover tip Mach"),
    (["bender", "--rotor", "froude", "--ac-bias", "100"], "--ac-bias must be in [1, 10]"),
    (["bender", "--rotor", "froude", "--ac-bias", "1e308"], "--ac-bias must be in [1, 10]"),
    (["aero", "--mach", "1e-300", "--reduced-frequency", "0.2", "--flap-chord-ratio", "0.2"],
     "--mach 1e-300 --reduced-frequency 0.2 --flap-chord-ratio 0.2: the model gives no finite"),
    (["aero", "--mach", "0.4", "--reduced-frequency", "1e308", "--flap-chord-ratio", "0.2"],
     "--reduced-frequency 1e+308"),
    (["aero", "--mach", "0.4", "--reduced-frequency", "0.2", "--flap-chord-ratio", "1e-300"],
     "--flap-chord-ratio 1e-300: hinge position"),
]


@pytest.mark.parametrize(("argv", "message"), CASES, ids=[" ".join(c[0][:4]) for c in CASES])
def test_out_of_range_value_is_one_line_naming_the_flag(argv, message, capsys):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert message in captured.err
    assert "Traceback" not in captured.err and "RuntimeWarning" not in captured.err
    assert captured.out == ""


@pytest.mark.parametrize("argv", [
    ["check", ""], ["damping", "", "--channel", "Hall"], ["config", "show", "--rotor", ""],
    ["predict", "--rotor", "", "--rpm", "900", "--harmonic", "3", "--voltage-rms", "95"],
    ["identify", "somewhere", "--out", ""], ["identify", "somewhere", "--write-rotor", ""],
], ids=lambda a: " ".join(a[:2]))
def test_empty_path_is_refused_not_taken_as_the_current_folder(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert "empty path" in capsys.readouterr().err


def test_check_on_a_file_says_it_is_a_file(tmp_path, capsys):
    sheet = tmp_path / "runsheet.csv"
    sheet.write_text("run_id\n")
    assert main(["check", str(sheet)]) == 2
    out = capsys.readouterr().out
    assert "is a file, not a campaign folder" in out and "not found" not in out
