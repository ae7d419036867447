"""Campaign and run-sheet validation (JSON schemas), listing and targets."""

from pathlib import Path

import pytest

from smartrotor.errors import ConfigError
from smartrotor.records import campaign as cp

ROOT = Path(__file__).resolve().parents[2]


def test_runsheet_file_pattern_comes_from_the_reader_registry():
    from smartrotor.records.registry import file_pattern, suffixes

    schema = cp.load_schema("runsheet")
    patterns = [p["pattern"] for p in schema["properties"]["file"]["allOf"]]
    assert file_pattern() in patterns
    row = {"run_id": "a", "test": "response", "series": "s", "rpm": 0.0, "excitation_hz": 5.0,
           "voltage_rms": 1.0, "ac_bias": 1.0, "collective_deg": 0.0, "bearing": False,
           "notes": ""}
    for suffix in suffixes():
        cp.validate_row({**row, "file": f"records/x{suffix.upper()}"}, "here")
    with pytest.raises(ConfigError, match="file"):
        cp.validate_row({**row, "file": "records/x.xlsx"}, "here")


def test_readme_lists_every_registered_format():
    from smartrotor.records.registry import formats_markdown

    text = (ROOT / "data/raw/README.md").read_text()
    block = text.split("<!-- formats:begin -->\n")[1].split("\n<!-- formats:end -->")[0]
    assert block == formats_markdown()


@pytest.mark.parametrize("name", ["rig-froude-hover", "rig-mach-vacuum"])
def test_bundled_campaigns_are_valid_and_labelled_synthetic(name):
    folder = ROOT / "data/raw" / name
    cfg = cp.load_campaign(folder)
    assert cfg.synthetic is True
    assert "SYNTHETIC" in (folder / "campaign.yaml").read_text()
    rows = cp.read_runsheet(folder)
    assert {r["test"] for r in rows} == {"response", "ringdown"}


def test_bundled_data_stays_small():
    size = sum(p.stat().st_size for p in (ROOT / "data/raw").rglob("*") if p.is_file())
    assert size < 5_000_000


@pytest.mark.parametrize("edit,match", [
    (lambda t: t.replace("facility: hover_stand", "facility: moon"), "facility"),
    (lambda t: t.replace("Hall: flap", "Hall: flapp"), "channels/Hall"),
    (lambda t: t.replace("  Drive: drive\n", "  Drive: flap\n"), "mapped twice"),
    (lambda t: t.replace("polynomial:", "gain: 2\n    polynomial:"), "calibration/flap"),
    (lambda t: t + "colour: red\n", "colour"),
])
def test_campaign_schema_errors_name_the_key(campaign, edit, match):
    path = campaign / "campaign.yaml"
    path.write_text(edit(path.read_text()))
    with pytest.raises(ConfigError, match=match) as exc:
        cp.load_campaign(campaign)
    assert "campaign.yaml" in str(exc.value)


@pytest.mark.parametrize("old,new,match", [
    (",response,", ",steady,", "test"),
    (",95,1,0,false,", ",95,1,0,maybe,", "bearing"),
    (",900,60,", ",fast,60,", "rpm"),
])
def test_runsheet_row_errors(campaign, old, new, match):
    path = campaign / "runsheet.csv"
    path.write_text(path.read_text().replace(old, new, 1))
    with pytest.raises(ConfigError, match=match):
        cp.read_runsheet(campaign)


def test_runsheet_duplicate_run_id(campaign):
    path = campaign / "runsheet.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines + [lines[1]]) + "\n")
    with pytest.raises(ConfigError, match="not unique"):
        cp.read_runsheet(campaign)
    assert len(cp.list_runs(campaign)) == len(lines) - 1  # tolerant listing keeps the first


def test_response_needs_excitation_frequency(campaign):
    path = campaign / "runsheet.csv"
    path.write_text(path.read_text().replace(",900,60,95,", ",900,,95,", 1))
    with pytest.raises(ConfigError, match="excitation_hz"):
        cp.read_runsheet(campaign)


def test_list_campaigns(campaign, tmp_path):
    raw = campaign.parent
    (raw / "not-a-campaign").mkdir()
    assert cp.list_campaigns(raw) == ["camp"]


def test_every_schema_problem_is_reported(campaign):
    """Three independent mistakes in campaign.yaml: all three named, one per line."""
    path = campaign / "campaign.yaml"
    text = path.read_text().replace("facility: hover_stand", "facility: moon")
    text = text.replace("Hall: flap", "Hall: flapp").replace("min_revolutions: 5",
                                                             "min_revolutions: 0")
    path.write_text(text)
    with pytest.raises(cp.CampaignError) as exc:
        cp.load_campaign(campaign)
    keys = {p.key for p in exc.value.problems}
    assert {"facility", "channels/Hall", "min_revolutions"} <= keys
    assert len(str(exc.value).splitlines()) == len(exc.value.problems) >= 3
    assert all("campaign.yaml" in line for line in str(exc.value).splitlines())
    assert "more problems" not in str(exc.value)


def test_every_runsheet_problem_is_reported(campaign):
    path = campaign / "runsheet.csv"
    lines = path.read_text().splitlines()
    lines[1] = lines[1].replace(",response,", ",steady,")
    lines[2] = lines[2].replace(",900,", ",fast,", 1)
    lines.append(lines[3])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(cp.CampaignError) as exc:
        cp.read_runsheet(campaign)
    found = {(p.line, p.key) for p in exc.value.problems}
    assert (2, "test") in found and (3, "rpm") in found and (len(lines), "run_id") in found


def test_folder_name_is_the_identity(campaign):
    path = campaign / "campaign.yaml"
    path.write_text(path.read_text().replace("name: camp", "name: other-name"))
    cfg = cp.load_campaign(campaign)
    assert cfg.name == "camp"
    assert [w.key for w in cfg.warnings] == ["name"] and not cfg.warnings[0].fatal


def test_resolve_record_file(campaign, tmp_path):
    assert cp.resolve_record_file(campaign, "records/a.tdms") == campaign / "records/a.tdms"
    (campaign / "records" / "out.csv").symlink_to(tmp_path)
    for bad, match in (("../x.csv", r"'\.\.'"), ("/etc/passwd.csv", "absolute"),
                       ("C:\\data\\x.csv", "absolute"), ("records/out.csv/x.csv", "outside"),
                       ("", "empty"), ("records/a{run}.tdms", "wildcards"),
                       ("records/a<i>.tdms", "path variable")):
        with pytest.raises(ConfigError, match=match) as exc:
            cp.resolve_record_file(campaign, bad, "runsheet.csv line 7")
        assert "runsheet.csv line 7" in str(exc.value)


def _yaml_problems(campaign, text):
    (campaign / "campaign.yaml").write_text(text)
    with pytest.raises(cp.CampaignError) as exc:
        cp.load_campaign(campaign)
    return exc.value.problems


def test_yaml_alias_bomb_is_refused_before_it_is_built(campaign):
    """Nine levels of nine aliases (9**9 values): one short problem, not a 300 MB message."""
    bomb = 'a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]\n'
    for i in range(1, 9):
        bomb += f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n"
    text = (campaign / "campaign.yaml").read_text()
    problems = _yaml_problems(campaign, bomb + text.replace("description:", "notes: *a8\n"
                                                              "description:", 1))
    assert len(problems) == 1 and "alias" in problems[0].message
    assert len(str(problems[0])) < 500


@pytest.mark.parametrize("edit,match", [
    (lambda t: t.replace("description:", "notes: " + "[" * 20000 + "]" * 20000
                         + "\ndescription:", 1), "nested too deeply"),
    (lambda t: t.replace("description:", "notes: &r [1, *r]\ndescription:", 1), "recursive"),
    (lambda t: t.replace("rotor: froude", "rotor: froude\nrotor: mach"), "given twice"),
    (lambda t: t.replace("rotor: froude", "rotor: !!python/object/apply:os.getcwd []"),
     "not valid YAML"),
    (lambda t: t.replace("sample_rate_hz: 1000.0", "sample_rate_hz: .nan"), "finite"),
    (lambda t: t.replace("sample_rate_hz: 1000.0", "sample_rate_hz: .inf"), "finite"),
    (lambda t: t.replace("  Hall: flap", "  1: flap"), "not text"),
    (lambda t: t.replace("  Hall: flap", "  ~: flap"), "not text"),
])
def test_campaign_yaml_that_yaml_reads_but_the_pipeline_must_not_trust(campaign, edit, match):
    path = campaign / "campaign.yaml"
    problems = _yaml_problems(campaign, edit(path.read_text()))
    assert any(match in p.message for p in problems), [str(p) for p in problems]
    assert all(p.file == str(path) for p in problems)


def test_campaign_yaml_with_a_byte_order_mark_reads(campaign):
    path = campaign / "campaign.yaml"
    path.write_text("\ufeff" + path.read_text(), encoding="utf8")
    assert cp.load_campaign(campaign).rotor == "froude"


def _sheet(campaign):
    path = campaign / "runsheet.csv"
    lines = path.read_text().splitlines()
    return path, lines[0], lines[1:]


def test_runsheet_with_a_byte_order_mark_and_empty_spreadsheet_rows(campaign):
    """Excel's "CSV UTF-8" starts with a BOM and may end rows of empty cells: both harmless."""
    path, header, rows = _sheet(campaign)
    blank = "," * (header.count(","))
    path.write_text("\ufeff" + "\n".join([header, rows[0], blank, *rows[1:], blank, blank])
                    + "\n", encoding="utf8")
    lines, problems = cp.runsheet_problems(campaign)
    assert problems == []
    assert [i for i, _ in lines] == [2, 4, 5, 6, 7]
    assert len(cp.read_runsheet(campaign)) == 5


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "NaN"])
def test_runsheet_non_finite_numbers_are_refused(campaign, value):
    path, header, rows = _sheet(campaign)
    cells = rows[0].split(",")
    cells[header.split(",").index("voltage_rms")] = value
    path.write_text("\n".join([header, ",".join(cells), *rows[1:]]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    assert [(p.line, p.key) for p in problems if p.fatal] == [(2, "voltage_rms")] * len(
        [p for p in problems if p.fatal])
    assert problems and value in problems[0].message


def test_runsheet_header_problems_name_the_cause(campaign):
    path, header, rows = _sheet(campaign)
    path.write_text("\n".join([header + ",rpm", *(r + ",1" for r in rows)]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    assert [(p.line, p.key) for p in problems] == [(1, "rpm")] and "twice" in problems[0].message
    path.write_text("\n".join(x.replace(",", ";") for x in [header, *rows]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    assert len(problems) == 1 and "semicolons" in problems[0].message


def test_runsheet_repeated_file_and_extra_cells(campaign):
    """A second row naming the same record would give one measurement to two test points."""
    path, header, rows = _sheet(campaign)
    again = rows[0].split(",", 1)[1]
    path.write_text("\n".join([header, *rows, "copy," + again.replace("records/", "./records/"),
                               rows[1] + ",stray,cells"]) + "\n")
    lines, problems = cp.runsheet_problems(campaign)
    fatal = [(p.line, p.key) for p in problems if p.fatal]
    assert fatal == [(7, "file"), (8, "run_id")], [str(p) for p in problems]
    assert "line 2" in next(p.message for p in problems if p.line == 7)
    assert any(p.line == 8 and not p.fatal and "2 cell(s)" in p.message for p in problems)
    assert cp.repeated_rows(lines) == [(7, "file", next(p.message for p in problems
                                                          if p.line == 7)),
                                       (8, "run_id", next(p.message for p in problems
                                                          if p.line == 8 and p.fatal))]


def test_missing_property_names_its_key(campaign):
    path, header, rows = _sheet(campaign)
    cols = header.split(",")
    k = cols.index("bearing")
    path.write_text("\n".join(",".join(c for j, c in enumerate(r.split(",")) if j != k)
                              for r in [header, *rows]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    assert {p.key for p in problems} == {"bearing"}


@pytest.mark.parametrize("name,ok", [("camp-1.b_c", True), ("with space", False),
                                     ("ünïcode", False), ("-dash", False), ("index", False),
                                     ("logs", False)])
def test_folder_name_problems(tmp_path, name, ok):
    problems = cp.folder_name_problems(tmp_path / name)
    assert (problems == []) is ok
    assert all(name in p.message and p.fatal for p in problems)


def test_runsheet_line_numbers_after_a_cell_with_a_line_break(campaign):
    """A spreadsheet cell with Alt-Enter is one quoted cell over two lines: later rows keep
    their own line numbers."""
    path, header, rows = _sheet(campaign)
    first = rows[0].rsplit(",", 1)[0] + ',"two\nlines"'
    path.write_text("\n".join([header, first, *rows[1:]]) + "\n")
    lines = cp.read_runsheet_lines(path)
    assert [i for i, _ in lines] == [2, 4, 5, 6, 7]
    assert lines[0][1]["notes"] == "two\nlines"


@pytest.mark.parametrize("run_id, ok", [
    ("run-" + "0" * 19, True), ("run-" + "0" * 20, False), ("run_" + "AB" * 20, False),
    ("r" * 100, False), ("p" + "".join(map(str, range(52))), True),
    ("q" + "".join(map(str, range(60))), False)])
def test_run_ids_the_workflow_engine_cannot_plan_are_refused(campaign, run_id, ok):
    """Reference: Snakemake's PeriodicityDetector refuses a wildcard value ending in a part
    repeated 20 times; longer names than MAX_NAME are refused too (file-name limits)."""
    path, header, rows = _sheet(campaign)
    first = rows[0].split(",", 1)
    path.write_text("\n".join([header, f"{run_id},{first[1]}", *rows[1:]]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    bad = [p for p in problems if p.fatal and p.key == "run_id"]
    assert (bad == []) is ok, [str(p) for p in problems]
    assert (run_id in cp.list_runs(campaign)) is ok
    if not ok:
        assert bad[0].line == 2 and "not usable" in bad[0].message
        assert len(bad[0].message) < 300                 # a long id is shortened


def test_run_ids_differing_in_case_and_two_names_of_one_record_are_repeats(campaign):
    """p0.h5 and P0.h5 are one file on macOS and Windows; a link beside its target is one
    record, which must not give two test points."""
    path, header, rows = _sheet(campaign)
    run0, rest0 = rows[0].split(",", 1)
    file0 = rest0.split(",", 1)[0]
    alias = file0.replace("records/", "records/alias-")
    (campaign / alias).symlink_to((campaign / file0).name)
    path.write_text("\n".join([header, *rows, f"{run0.upper()}x,{rest0}".replace(
        file0, "records/none.csv"), f"{run0.upper()},{rest0}".replace(file0, "records/n2.csv"),
        f"other,{rest0}".replace(file0, alias)]) + "\n")
    lines, problems = cp.runsheet_problems(campaign)
    repeats = cp.repeated_rows(lines, campaign)
    assert [(i, key) for i, key, _ in repeats] == [(8, "run_id"), (9, "file")], repeats
    assert "case does not count" in repeats[0][2] and "line 2" in repeats[1][2]


def test_spreadsheet_columns_and_odd_flags_are_said_once_and_plainly(campaign):
    """Found by fuzzing: Excel's trailing empty columns gave a nameless 'unknown column' warning
    on every row; a bad bearing value was reported twice without saying what is accepted."""
    path, header, rows = _sheet(campaign)
    k = header.split(",").index("bearing")
    first = rows[0].split(",")
    first[k] = "Ja"
    path.write_text("\n".join([header + ",extra,,", ",".join(first) + ",1,,",
                               *(r + ",2,," for r in rows[1:])]) + "\n")
    _, problems = cp.runsheet_problems(campaign)
    extra = [p for p in problems if "unknown run-sheet column" in p.message]
    assert [(p.line, p.key, p.fatal) for p in extra] == [(1, "extra", False)]
    assert not [p for p in problems if "without a name" in p.message]
    bearing = [p for p in problems if p.key == "bearing"]
    assert len(bearing) == 1 and "yes/no" in bearing[0].message and bearing[0].line == 2


def test_a_calibration_for_no_mapped_channel_is_said(campaign):
    """Found by fuzzing: a calibration of an unmapped channel was silently ignored."""
    path = campaign / "campaign.yaml"
    text = path.read_text()
    path.write_text(text.replace("calibration:\n", "calibration:\n  thrust:\n    gain: 2.0\n"
                                 "    input_unit: V\n    unit: N\n", 1))
    warnings = [p for p in cp.load_campaign(campaign).warnings if p.key == "calibration/thrust"]
    assert len(warnings) == 1 and not warnings[0].fatal and "applies to nothing" in \
        warnings[0].message


def test_two_hard_links_of_one_record_are_repeats(campaign):
    """A hard link is a second name of one file, like a symbolic link: the later row is a
    repeated file (no job, no numbers), not a second test point with the same numbers."""
    path, header, rows = _sheet(campaign)
    run0, rest0 = rows[0].split(",", 1)
    file0 = rest0.split(",", 1)[0]
    alias = file0.replace("records/", "records/hard-")
    (campaign / alias).hardlink_to(campaign / file0)
    path.write_text("\n".join([header, *rows, f"other,{rest0}".replace(file0, alias)]) + "\n")
    lines, _ = cp.runsheet_problems(campaign)
    repeats = cp.repeated_rows(lines, campaign)
    assert [(i, key) for i, key, _ in repeats] == [(len(rows) + 2, "file")], repeats
    assert "line 2" in repeats[0][2]
