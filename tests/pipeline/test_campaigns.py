"""The campaign table the workflow is built from (smartrotor.pipeline.campaigns), and the summary.

References: the campaign folder format of data/raw/README.md -- a campaign that parses gets its
runs, anything else is a failed campaign naming every problem; no input a user can write makes
the table raise.
"""

import json
from pathlib import Path

import pytest

from smartrotor.config import resolve_rotor_path
from smartrotor.pipeline.campaigns import (
    Layout,
    campaign_entry,
    campaign_table,
    record_input,
    rotor_file,
    write_status,
)
from smartrotor.pipeline.summary import run_summary
from smartrotor.records import campaign as cp


def test_a_campaign_that_parses_gets_its_runs(campaign):
    entry = campaign_entry(campaign)
    assert entry.ok and entry.name == "camp"
    assert sorted(entry.runs) == ["r2000-10hz", "r900-1rev", "r900-4rev", "rd1", "rd2"]
    assert all(record_input(entry, r) for r in entry.runs)


def test_failed_campaigns_name_every_problem(campaign, tmp_path):
    raw = campaign.parent
    bad = raw / "bad-yaml"
    bad.mkdir()
    text = (campaign / "campaign.yaml").read_text()
    (bad / "campaign.yaml").write_text(text.replace("facility: hover_stand", "facility: moon")
                                       .replace("Hall: flap", "Hall: flapp"))
    (bad / "runsheet.csv").write_text((campaign / "runsheet.csv").read_text())
    (raw / "no-yaml").mkdir()
    (raw / "bad name!").mkdir()
    (raw / "index").mkdir()
    (raw / ".hidden").mkdir()
    table = {e.name: e for e in campaign_table(raw)}
    assert set(table) == {"camp", "bad-yaml", "no-yaml", "bad name!", "index"}
    assert table["camp"].ok
    problems = [str(p) for p in table["bad-yaml"].problems]
    assert not table["bad-yaml"].ok and len(problems) >= 2
    assert any("facility" in p for p in problems) and any("Hall" in p for p in problems)
    assert "campaign.yaml" in str(table["no-yaml"].problems[0])
    assert "not usable" in table["bad name!"].problems[0].message
    assert "reserved" in table["index"].problems[0].message


def test_rows_that_cannot_be_jobs_and_files_that_cannot_be_read(campaign):
    sheet = campaign / "runsheet.csv"
    lines = sheet.read_text().splitlines()
    lines.append(lines[1].replace("r900-4rev", "r900-4rev"))                 # repeated run id
    lines.append(lines[1].replace("r900-4rev", "with space"))                # not a job name
    lines.append(lines[1].replace("r900-4rev", "gone").replace("records/a.tdms",
                                                               "records/missing.tdms"))
    lines.append(lines[1].replace("r900-4rev", "escape").replace("records/a.tdms",
                                                                 "../../etc/passwd.csv"))
    sheet.write_text("\n".join(lines) + "\n")
    entry = campaign_entry(campaign)
    assert entry.ok
    assert "with space" not in entry.runs and list(entry.runs).count("r900-4rev") == 1
    assert record_input(entry, "gone") == [] and record_input(entry, "escape") == []


def test_rotor_file_resolves_bundled_names_and_campaign_relative_files(campaign):
    cfg = cp.load_campaign(campaign)
    assert rotor_file(cfg) == resolve_rotor_path(cfg.rotor)
    (campaign / "my_rotor.yaml").write_text(resolve_rotor_path("froude").read_text())
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace(f"rotor: {cfg.rotor}", "rotor: my_rotor.yaml"))
    assert rotor_file(cp.load_campaign(campaign)) == campaign / "my_rotor.yaml"


def test_summary_lists_failed_campaigns_records_and_identified_values(campaign, tmp_path):
    raw = campaign.parent
    (raw / "no-yaml").mkdir()
    layout = Layout(raw, tmp_path / "processed", tmp_path / "reports")
    for entry in campaign_table(raw):
        write_status(entry, layout.status(entry.name))
    out = layout.out("camp")
    (out / "test_points.csv").write_text(
        "run_id,status,error\nr1,ok,\nr2,failed,\"data/raw/camp/records/x.csv: record file not "
        "found\nsecond line\"\n")
    (out / "ringdowns.csv").write_text("run_id,status,error\nrd1,ok,\n")
    (out / "identified.csv").write_text(
        "campaign,parameter,value,ci_low,ci_high,method,n\n"
        "camp,zeta,0.1966,0.1962,0.1972,moving block,3\ncamp,mu_no_bearing,0.5,0,,x,4\n")
    text, failed = run_summary(layout, ["camp", "no-yaml"])
    assert failed
    assert "campaigns: 2 (1 ok, 1 failed); records: 3 (2 ok, 1 failed)" in text
    assert "FAILED campaign no-yaml" in text and "campaign.yaml" in text
    assert "failed r2: data/raw/camp/records/x.csv: record file not found" in text
    assert "second line" not in text
    assert "ζ = 0.1966 [0.1962, 0.1972]" in text and "interval not bounded" in text
    # the index was not written (a run stopped by an internal error): the summary says so
    assert "report: not written" in text and "see the log" in text
    Path(layout.index).parent.mkdir(parents=True, exist_ok=True)
    Path(layout.index).write_text("<html></html>")
    assert f"report: {layout.index}" in run_summary(layout, ["camp", "no-yaml"])[0]
    status = json.loads(layout.status("no-yaml").read_text())
    assert status["status"] == "failed" and status["problems"]
    assert "no longer in" not in run_summary(layout, ["camp", "no-yaml"])[0]
    # a campaign renamed in data/raw: its earlier outputs are named, not used, not deleted
    text = run_summary(layout, ["camp"])[0]
    assert f"outputs of campaigns no longer in {raw}: {layout.out('no-yaml')}/" in text
    assert "campaigns: 1 (1 ok, 0 failed)" in text and layout.status("no-yaml").is_file()


@pytest.mark.parametrize("content", ["", "not: [valid", "- a\n- list\n",
                                     "!!python/object:os.system x"])
def test_nothing_written_in_campaign_yaml_makes_the_table_raise(campaign, content):
    (campaign / "campaign.yaml").write_text(content)
    entry = campaign_entry(campaign)
    assert not entry.ok and entry.problems


@pytest.mark.parametrize("spec,match", [
    ("../../../../etc/passwd", "leaves the campaign"),
    ("/etc/passwd.yaml", "absolute path"),
    ("nothere.yaml", "not found"),
    ("outside.yaml", "outside the campaign"),      # a symbolic link leaving the campaign
    ("broken.yaml", "rotor file 'broken.yaml'"),   # not a rotor configuration
    ("'rot <i>.yaml'", "path variable"),          # Snakemake would stop the whole run
    ("'rot{x}.yaml'", "wildcards"),
])
def test_a_rotor_file_outside_the_campaign_or_unreadable_fails_the_campaign(campaign, spec,
                                                                             match):
    (campaign / "outside.yaml").symlink_to(resolve_rotor_path("froude"))
    (campaign / "broken.yaml").write_text("just: text\n")
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace("rotor: froude", f"rotor: {spec}"))
    entry = campaign_entry(campaign)
    assert not entry.ok and entry.runs == {}
    problems = [p for p in entry.problems if p.key == "rotor"]
    assert problems and match in problems[0].message and problems[0].file == str(path)
    assert "root:" not in str(problems[0])                          # never a file's content
    from smartrotor.pipeline.campaigns import campaign_problems

    assert any(p.key == "rotor" and match in p.message for p in campaign_problems(campaign))


def test_a_rotor_file_inside_the_campaign_is_accepted(campaign):
    (campaign / "rotors").mkdir()
    (campaign / "rotors" / "mine.yaml").write_text(resolve_rotor_path("froude").read_text())
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace("rotor: froude", "rotor: rotors/mine.yaml"))
    assert campaign_entry(campaign).ok


def test_a_record_named_twice_gets_one_job(campaign):
    sheet = campaign / "runsheet.csv"
    lines = sheet.read_text().splitlines()
    lines.append(lines[1].replace("r900-4rev", "copy-of-a"))
    sheet.write_text("\n".join(lines) + "\n")
    entry = campaign_entry(campaign)
    assert entry.ok and "copy-of-a" not in entry.runs and "r900-4rev" in entry.runs


def test_the_table_never_raises_on_deep_yaml(campaign):
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text() + "notes: " + "[" * 50000 + "]" * 50000 + "\n")
    entry = campaign_entry(campaign)
    assert not entry.ok and "nested too deeply" in str(entry.problems[0])


def test_a_folder_name_no_output_path_can_carry_is_summarised(campaign, tmp_path):
    """No job can write its status: the summary (and the index) read its problem directly."""
    import shutil

    raw = campaign.parent
    shutil.copytree(campaign, raw / "with space")
    layout = Layout(raw, tmp_path / "processed", tmp_path / "reports")
    text, failed = run_summary(layout, [e.name for e in campaign_table(raw)])
    assert failed and "FAILED campaign with space" in text and "not usable" in text
    assert "not processed" not in text.split("FAILED campaign with space")[1]


@pytest.mark.parametrize("spec", ["'rotors\\\\mine.yaml'", "'rotors/mine.yaml '"])
def test_the_rotor_file_is_spelled_as_record_files_are(campaign, spec):
    """A back-slash or a trailing blank: check said ok, the model jobs found no rotor file."""
    (campaign / "rotors").mkdir()
    (campaign / "rotors" / "mine.yaml").write_text(resolve_rotor_path("froude").read_text())
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace("rotor: froude", f"rotor: {spec}"))
    assert campaign_entry(campaign).ok
    assert rotor_file(cp.load_campaign(campaign)) == campaign / "rotors" / "mine.yaml"


@pytest.mark.parametrize("encoding", ["utf-16", "cp1252"])
def test_a_rotor_file_saved_by_a_windows_editor_loads(campaign, encoding):
    """Reference: the UTF-8 file itself (check crashed with a UnicodeDecodeError)."""
    from smartrotor.config import load_rotor

    text = resolve_rotor_path("froude").read_text(encoding="utf8")
    text = text.replace("description:", "# °C, é\ndescription:", 1)
    (campaign / "mine.yaml").write_bytes(text.encode(encoding))
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace("rotor: froude", "rotor: mine.yaml"))
    assert campaign_entry(campaign).ok
    assert load_rotor(campaign / "mine.yaml").blade == load_rotor("froude").blade


def test_check_warns_of_test_points_the_model_will_refuse(campaign):
    """Found by fuzzing: collective 45 deg passed check; every prediction of the row failed.
    Reference: the operating-point limits of smartrotor.physics.condition (±30 deg)."""
    from smartrotor.pipeline.campaigns import campaign_problems

    path, header, rows = (campaign / "runsheet.csv",
                          *(lambda ls: (ls[0], ls[1:]))((campaign / "runsheet.csv")
                                                         .read_text().splitlines()))
    cols = header.split(",")
    k = cols.index("collective_deg")
    cells = rows[0].split(",")
    cells[k] = "45"
    path.write_text("\n".join([header, ",".join(cells), *rows[1:]]) + "\n")
    problems = campaign_problems(campaign)
    model = [p for p in problems if "the model will refuse" in p.message]
    assert [(p.line, p.fatal) for p in model] == [(2, False)]
    assert "collective must be within" in model[0].message
