"""check_campaign and `smartrotor check`: every problem of a campaign folder, nothing run.

References: deliberately broken copies of the synthetic campaign, each with known problems.
"""

import json

from smartrotor.cli.main import main
from smartrotor.records.check import check_campaign


def _edit(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_clean_campaign_has_no_problem(campaign, capsys):
    assert check_campaign(campaign) == []
    assert main(["check", str(campaign)]) == 0
    assert "problems: []" in capsys.readouterr().out


def test_problems_listed_with_file_line_and_key(campaign, capsys):
    _edit(campaign / "campaign.yaml", "name: camp", "name: renamed")
    _edit(campaign / "campaign.yaml", "polynomial: [-20.0, 7.6, 0.08]",
          "polynomial: [-20.0, 7.6, -1.5]")
    sheet = campaign / "runsheet.csv"
    _edit(sheet, "records/c.csv", "records/none.csv")
    _edit(sheet, "r900-1rev,records/b.lvm,", "r900-1rev,../b.lvm,")
    (campaign / "records" / "rd2.tdms").write_bytes(b"garbage")
    problems = check_campaign(campaign)
    text = "\n".join(map(str, problems))
    assert "renamed" in text and any(p.key == "name" and not p.fatal for p in problems)
    assert "calibration_not_monotonic" in text and "Hall" in text
    assert any(p.line == 4 and p.key == "file" and "none.csv" in p.message for p in problems)
    assert any(p.line == 3 and "'..'" in p.message for p in problems)
    assert any(p.file.endswith("rd2.tdms") and "TDMS" in p.message for p in problems)
    assert main(["check", str(campaign), "--json"]) == 2
    out = json.loads(capsys.readouterr().out)
    assert out["n_fatal"] >= 4 and out["n_warnings"] == 1
    assert {"file", "line", "key", "message", "fatal"} == set(out["problems"][0])


def test_rates_and_channels_checked(campaign):
    _edit(campaign / "campaign.yaml", "sample_rate_hz: 1000.0", "sample_rate_hz: 2000.0")
    _edit(campaign / "campaign.yaml", "  OncePerRev: once_per_rev\n", "")
    problems = check_campaign(campaign)
    rate = [p for p in problems if "sample_rate_mismatch" in p.message]
    assert len(rate) == 5 and all(p.fatal for p in rate)
    assert any(p.key == "channels" and "once_per_rev" in p.message for p in problems)


def test_warnings_ok_flag(campaign):
    _edit(campaign / "campaign.yaml", "name: camp", "name: renamed")
    assert main(["check", str(campaign)]) == 2
    assert main(["check", str(campaign), "--warnings-ok"]) == 0


def test_a_folder_name_the_pipeline_cannot_use_is_a_problem(campaign, capsys):
    renamed = campaign.rename(campaign.parent / "campaign ünï")
    problems = check_campaign(renamed)
    assert problems and problems[0].fatal and "not usable" in problems[0].message
    assert main(["check", str(renamed)]) == 2
    assert "campaign ünï" in capsys.readouterr().out


def test_check_names_a_rotor_outside_the_campaign(campaign, capsys):
    _edit(campaign / "campaign.yaml", "rotor: froude", "rotor: ../other/rotor.yaml")
    assert main(["check", str(campaign)]) == 2
    out = capsys.readouterr().out
    assert "'rotor'" in out and "leaves the campaign" in out


def test_check_applies_the_balance_calibration_with_its_units(campaign):
    """Found by fuzzing: load units of pound-mass or a bridge unit of degC passed check and
    failed every response record in the run. Reference: the units' dimensions."""
    _edit(campaign / "campaign.yaml", "    input_unit: mV\n    offsets:",
          "    input_unit: degC\n    offsets:")
    problems = [p for p in check_campaign(campaign) if p.key == "calibration/balance"]
    assert problems and all(p.fatal and "degC" in p.message for p in problems)


def test_an_identical_copy_under_another_run_id_is_named(campaign, capsys):
    # the pipeline fails a row whose record has an earlier row's content (duplicate_record:
    # one record never stands for two test points); `check` names it before any run
    import shutil

    sheet = campaign / "runsheet.csv"
    lines = sheet.read_text().splitlines()
    first = next(line for line in lines[1:] if "records/b.lvm" in line)
    shutil.copyfile(campaign / "records" / "b.lvm", campaign / "records" / "b-copy.lvm")
    copy = first.replace("records/b.lvm", "records/b-copy.lvm").replace(
        first.split(",", 1)[0], "copy-of-b", 1)
    sheet.write_text("\n".join([*lines, copy]) + "\n")
    problems = check_campaign(campaign)
    dup = [p for p in problems if "duplicate_record" in p.message]
    assert len(dup) == 1 and dup[0].fatal and dup[0].key == "file"
    assert dup[0].line == len(lines) + 1 and "records/b.lvm" in dup[0].message
    assert main(["check", str(campaign)]) == 2
