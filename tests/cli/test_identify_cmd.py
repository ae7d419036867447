"""`smartrotor identify` on a campaign folder (the synthetic sensor-model campaign of conftest).

Reference: the campaign's ring-downs are exact viscous decays with ζ = 0.2 (the sensor model),
so ζ must come back with its interval holding 0.2; its flap amplitudes are made up, so μ gets
whatever status the data give — the command must report it, not fail.
"""

import json

import pytest

from smartrotor import load_rotor
from smartrotor.cli.main import main


def test_identify_json_ingests_and_reports_every_parameter(campaign, capsys, tmp_path):
    rotor_file = tmp_path / "identified.yaml"
    assert main(["identify", str(campaign), "--json", "--write-rotor", str(rotor_file),
                 "--points"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["campaign"] == "camp" and out["ingested"] is True
    assert out["processed"].endswith("processed/camp")
    rows = {(p["parameter"], p["method"]): p for p in out["parameters"]}
    zeta = rows[("zeta", "bench_ringdown_moving_block")]
    assert zeta["status"] == "ok" and zeta["n"] == 2
    assert zeta["ci_low"] < 0.2 < zeta["ci_high"]
    mu = rows[("mu_no_bearing", "forced_response_profile")]
    assert mu["status"] in {"ok", "not_identifiable", "at_bound", "no_interval"}
    assert all(p["run_id"] for p in out["points"])
    rotor = load_rotor(out["rotor_file"])
    assert rotor.provenance["damping.actuator_modal_damping"].source == "identified"
    assert rotor.damping.actuator_modal_damping == pytest.approx(zeta["value"], rel=1e-5)
    # a second run finds the processed tables and does not ingest again; with a threshold no
    # point can reach, no point carries mu and the row says so
    assert main(["identify", str(campaign), "--threshold", "10"]) == 0
    text = capsys.readouterr().out
    assert "ingested: False" in text and "parameter=zeta" in text
    mu_line = next(line for line in text.splitlines() if "parameter=mu_no_bearing" in line)
    assert "identifiable=False" in mu_line and "sensitive" in mu_line


def test_identify_bad_folder_gives_one_line_per_problem(tmp_path, capsys):
    assert main(["identify", str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a folder" in err
    (tmp_path / "empty").mkdir()
    assert main(["identify", str(tmp_path / "empty")]) == 2
    assert "no campaign.yaml" in capsys.readouterr().err
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "campaign.yaml").write_text("facility: wind_tunnel\nrotor: froude\n")
    assert main(["identify", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    # one line per problem, each a complete error naming the file
    assert len(err) == 2 and all(line.startswith("smartrotor identify: error: ") and
                                 "campaign.yaml" in line for line in err)


def test_identify_keeps_off_the_pipelines_tables_and_refuses_stale_ones(campaign, capsys,
                                                                         tmp_path):
    # fuzzing (session 11): the command wrote over the pipeline's identified.csv (which a later
    # `make run` did not redo), read tables older than the run sheet without a word, and gave a
    # traceback for --write-rotor naming a folder
    import os
    import time

    processed = campaign.parent.parent / "processed" / "camp"
    assert main(["identify", str(campaign), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["identified_csv"] == str(processed / "identify-cli" / "identified.csv")
    assert not (processed / "identified.csv").exists()
    assert main(["identify", str(campaign), "--write-rotor", str(tmp_path)]) == 2
    assert "is a folder" in capsys.readouterr().err
    sheet = campaign / "runsheet.csv"
    later = time.time() + 10
    os.utime(sheet, (later, later))
    assert main(["identify", str(campaign)]) == 2
    err = capsys.readouterr().err
    assert "stale" in err and "runsheet.csv" in err and "newer" in err
    assert "\n" not in err.strip()
    os.utime(sheet, (time.time() - 3600, time.time() - 3600))
    assert main(["identify", str(campaign)]) == 0
    capsys.readouterr()
    # fuzzing round 3: a record removed, or replaced by another file with an older time, was
    # not seen (only newer files were looked for, and missing ones skipped)
    record = campaign / "records" / "b.lvm"
    saved = record.read_bytes()
    record.unlink()
    assert main(["identify", str(campaign)]) == 2
    assert "b.lvm" in capsys.readouterr().err
    record.write_bytes(saved.replace(b"\t0.", b"\t1.", 1))
    os.utime(record, (time.time() - 7200, time.time() - 7200))
    assert main(["identify", str(campaign)]) == 2
    assert "another SHA-256" in capsys.readouterr().err


@pytest.mark.parametrize(("flag", "kind"), [("--out", "file"), ("--processed", "file"),
                                            ("--out", "uncreatable")])
def test_identify_output_folder_that_cannot_be_one_is_one_line(campaign, capsys, tmp_path,
                                                                flag, kind):
    """A file given as --out/--processed (or a folder under one) was a mkdir traceback."""
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    target = blocker if kind == "file" else blocker / "sub"
    assert main(["identify", str(campaign), flag, str(target)]) == 2
    err = capsys.readouterr().err
    assert f"{flag} {target}" in err and "Traceback" not in err


def test_identify_negative_threshold_is_refused(campaign, capsys):
    assert main(["identify", str(campaign), "--threshold", "-1"]) == 2
    assert "--threshold must be >= 0" in capsys.readouterr().err
