"""The workflow at batch scale, through ``make run``'s runner, in a scratch copy (slow).

References: the contract of the workflow issue -- bad data beside good campaigns is reported
(file, row or key) in the console summary, the index and ``smartrotor check``, never a
traceback, never a previous record's numbers; ``make run`` exits 0 (3 with STRICT); a second
run does nothing; adding a record reruns only its own jobs, its campaign's and the index;
removing a campaign removes its page.
"""

import shutil
import subprocess

import pytest
from workflow_project import PY, SNAKEMAKE, copy_project, edit, env, planned_jobs, rows, run, small

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """Two good campaigns and four bad ones, run once through the runner."""
    proj = copy_project(tmp_path_factory.mktemp("batch"))
    raw = proj / "data" / "raw"
    small(raw / "good-a", 1)
    small(raw / "good-b", 2)
    # a row naming a missing file, one leaving the campaign, one reaching into another
    small(raw / "missing-file", 3)
    sheet = raw / "missing-file" / "runsheet.csv"
    text = sheet.read_text(encoding="utf8")
    line = text.splitlines()[1]
    extra = [line.replace("p0,records/p0.tdms", "lost,records/not-there.tdms"),
             line.replace("p0,records/p0.tdms", "escape,../../../../etc/passwd.csv"),
             line.replace("p0,records/p0.tdms", "other,../good-a/records/p1.lvm"),
             # files whose names Snakemake would read as a wildcard or a path variable
             line.replace("p0,records/p0.tdms", "brace,records/p{x}.tdms"),
             line.replace("p0,records/p0.tdms", "angle,records/p<i>.tdms")]
    for name in ("p{x}.tdms", "p<i>.tdms"):
        shutil.copyfile(raw / "missing-file" / "records" / "p0.tdms",
                        raw / "missing-file" / "records" / name)
    sheet.write_text(text + "\n".join(extra) + "\n", encoding="utf8")
    # an invalid campaign.yaml (two problems at once)
    small(raw / "bad-yaml", 4)
    edit(raw / "bad-yaml" / "campaign.yaml", "facility: hover_stand", "facility: moon")
    edit(raw / "bad-yaml" / "campaign.yaml", "Hall: flap", "Hall: flapp")
    # a channel map naming a channel the files do not have
    small(raw / "bad-channels", 5)
    edit(raw / "bad-channels" / "campaign.yaml", "Hall: flap", "Hal: flap")
    # a malformed run sheet
    small(raw / "bad-sheet", 6)
    (raw / "bad-sheet" / "runsheet.csv").write_text("this is not,a run sheet\n1,2\n",
                                                    encoding="utf8")
    result = run(proj)
    return proj, result


def test_bad_data_is_reported_and_the_good_campaigns_run(project):
    proj, result = project
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-3000:]
    assert "Traceback" not in out
    assert "campaigns: 6 (4 ok, 2 failed)" in out
    assert "FAILED campaign bad-yaml" in out and "facility" in out and "channels" in out
    assert "FAILED campaign bad-sheet" in out and "runsheet.csv" in out
    assert "failed lost:" in out and "not-there.tdms" in out
    assert "failed escape:" in out and "leaves the campaign" in out
    assert "failed other:" in out
    assert "bad-channels [synthetic]: 0 of 5 records ok" in out and "'Hal'" in out
    for good in ("good-a", "good-b"):
        assert f"{good} [synthetic]: 5 of 5 records ok" in out
        assert (proj / "reports" / f"{good}.html").is_file()
        identified = rows(proj / "data/processed" / good / "identified.csv")
        assert any(r["parameter"] == "zeta" and float(r["value"]) > 0 for r in identified)
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "bad-yaml" in index and "moon" in index and "not a run sheet" not in index
    assert "bad-sheet" in index and "runsheet.csv" in index
    # no trace of another record's numbers in the failed rows
    points = {r["run_id"]: r for r in rows(proj / "data/processed/missing-file/test_points.csv")}
    assert "failed brace:" in out and "failed angle:" in out and "rename it" in out
    for run_id in ("lost", "escape", "other", "brace", "angle"):
        assert points[run_id]["status"] == "failed"
        assert points[run_id]["flap_amplitude_deg"] == ""
    preds = {r["run_id"]: r for r in rows(proj / "data/processed/missing-file/predictions.csv")}
    assert all(preds[r]["status"] == "failed" for r in ("lost", "escape", "other"))


def test_strict_exits_non_zero_and_a_second_run_does_nothing(project):
    proj, _ = project
    again = run(proj, "--strict")
    assert again.returncode == 3, again.stdout[-2000:] + again.stderr[-2000:]
    assert "up to date: nothing to do" in again.stdout
    assert "STRICT" in again.stderr and "Traceback" not in again.stdout + again.stderr


def test_check_names_every_problem(project):
    proj, _ = project
    raw = proj / "data" / "raw"
    for name, words in (("bad-yaml", ("facility", "Hall")), ("bad-sheet", ("runsheet.csv",)),
                        ("bad-channels", ("Hal",)), ("missing-file", ("not-there.tdms",
                                                                        "passwd"))):
        res = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(raw / name)],
                             cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
        assert res.returncode == 2, (name, res.stdout, res.stderr)
        text = res.stdout + res.stderr
        assert "Traceback" not in text
        for word in words:
            assert word in text, (name, word, text)
    good = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(raw / "good-a")],
                          cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
    assert good.returncode == 0, good.stdout + good.stderr


def test_adding_a_record_reruns_only_its_own_jobs(project):
    proj, _ = project
    camp = proj / "data" / "raw" / "good-a"
    sheet = camp / "runsheet.csv"
    before = sheet.read_text(encoding="utf8")
    shutil.copy(camp / "records" / "p1.lvm", camp / "records" / "p9.lvm")
    line = before.splitlines()[2].replace("p1,records/p1.lvm", "p9,records/p9.lvm")
    assert line.startswith("p9,")
    sheet.write_text(before + line + "\n", encoding="utf8")
    try:
        jobs = planned_jobs(proj)
    finally:
        sheet.write_text(before, encoding="utf8")
        (camp / "records" / "p9.lvm").unlink()
    assert jobs == {"check_campaign": 1, "ingest_record": 1, "process_campaign": 1,
                    "identify_campaign": 1,
                    "predict_campaign": 1, "curves_campaign": 1, "report_campaign": 1,
                    "report_index": 1, "all": 1}, jobs


def test_removing_a_campaign_removes_its_page(project):
    proj, _ = project
    shutil.rmtree(proj / "data" / "raw" / "good-b")
    result = run(proj)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert not (proj / "reports" / "good-b.html").exists()
    assert not (proj / "reports" / "figures" / "good-b").exists()
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "good-b" not in index and "good-a" in index
    gathered = rows(proj / "data" / "processed" / "identified_parameters.csv")
    assert "good-b" not in {r["campaign"] for r in gathered}
    assert {"good-a", "missing-file"} <= {r["campaign"] for r in gathered}


def test_snakemake_report_archive_holds_figures_and_captions(project, tmp_path):
    import zipfile

    proj, _ = project
    archive = tmp_path / "report.zip"
    res = subprocess.run([SNAKEMAKE, "--report", str(archive), "--cores", "1"], cwd=proj,
                         env=env(), capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    with zipfile.ZipFile(archive) as z:
        names = z.namelist()
        page = next(n for n in names if n.endswith("report.html"))
        html = z.read(page).decode("utf8", errors="ignore")
    assert sum(n.endswith(".svg") for n in names) >= 4          # series, ring-down figures
    assert any(n.endswith("test_points.csv") for n in names)
    # the captions (workflow/report/*.rst), rendered for the campaign
    assert "Figures of campaign good-a" in html
    assert "noise floor of each harmonic" in html
