"""The workflow beside inputs nobody listed (slow): folder names, paths leaving a campaign, a
record on two rows, a record replaced by an older file.

Reference: the contract of the workflow issue -- bad data beside good campaigns is reported
(file, row or key), never a traceback, never a previous record's numbers.
"""

import os
import shutil
import subprocess

import pytest
from workflow_project import PY, copy_project, edit, env, planned_jobs, rows, run, small

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def attacked(tmp_path_factory):
    """A good campaign beside inputs nobody listed, run once through the runner."""
    proj = copy_project(tmp_path_factory.mktemp("attacked"))
    raw = proj / "data" / "raw"
    small(raw / "good-a", 1)
    # a folder name no output path can carry: it stopped the whole workflow
    shutil.copytree(raw / "good-a", raw / "with space")
    # a rotor file leaving the campaign: /etc/passwd was read as a rotor
    shutil.copytree(raw / "good-a", raw / "rotor-escape")
    edit(raw / "rotor-escape" / "campaign.yaml", "rotor: froude",
         "rotor: ../../../../etc/passwd")
    # a record named on two rows (the second had the first one's numbers), in a spreadsheet
    # export (a BOM, empty rows)
    small(raw / "dup-file", 2, n=1)
    sheet = raw / "dup-file" / "runsheet.csv"
    lines = sheet.read_text(encoding="utf8").splitlines()
    sheet.write_text("\ufeff" + "\n".join([*lines, lines[1].replace("p0,", "p9,", 1),
                                            "," * lines[0].count(",")]) + "\n",
                     encoding="utf8")
    (raw / "stray.txt").write_text("not a campaign\n")
    return proj, run(proj)


def test_inputs_nobody_listed_are_named_and_the_good_campaign_runs(attacked):
    proj, result = attacked
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-3000:]
    assert "Traceback" not in out
    assert "campaigns: 4 (2 ok, 2 failed)" in out
    assert "FAILED campaign with space" in out and "not usable" in out
    assert "FAILED campaign rotor-escape" in out and "[rotor]" in out
    assert "root:" not in out                                  # nothing of /etc/passwd
    assert "dup-file [synthetic]: 3 of 4 records ok" in out
    assert "failed p9:" in out and "line 2" in out
    assert "good-a [synthetic]: 5 of 5 records ok" in out
    identified = rows(proj / "data/processed/good-a/identified.csv")
    assert any(r["parameter"] == "zeta" and float(r["value"]) > 0 for r in identified)
    index = (proj / "reports" / "index.html").read_text(encoding="utf8")
    assert "with space" in index and "rotor-escape" in index and "record p9 failed" in index
    points = {r["run_id"]: r for r in rows(proj / "data/processed/dup-file/test_points.csv")}
    assert points["p9"]["status"] == "failed" and points["p9"]["flap_amplitude_deg"] == ""
    for name, word in (("with space", "not usable"), ("rotor-escape", "leaves the campaign"),
                       ("dup-file", "also the record")):
        res = subprocess.run([PY, "-m", "smartrotor.cli.main", "check", str(proj / "data/raw"
                                                                              / name)],
                             cwd=proj, env=env(), capture_output=True, text=True, timeout=300)
        assert res.returncode == 2 and word in res.stdout, (name, res.stdout, res.stderr)


def test_a_record_replaced_by_an_older_file_is_ingested_again(attacked):
    """``cp -p`` of another record: an older time than the outputs, different numbers."""
    proj, _ = attacked
    assert planned_jobs(proj) == {}
    camp = proj / "data" / "raw" / "good-a"
    other = proj / "other"
    small(other, 7)
    target = camp / "records" / "p1.lvm"
    before, content = target.stat().st_mtime_ns, target.read_bytes()
    shutil.copy2(other / "records" / "p1.lvm", target)
    os.utime(target, ns=(before - 10**9, before - 10**9))
    assert target.read_bytes() != content
    jobs = planned_jobs(proj)
    assert jobs.get("ingest_record") == 1 and jobs.get("report_index") == 1, jobs
