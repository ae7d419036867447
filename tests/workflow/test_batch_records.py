"""The runner without Snakemake's records of earlier runs, and beside a run in progress (slow).

References: the contract of the workflow issue -- never a stale number shown as ok, raw data
never modified, an interrupted run resumes by rerunning it; found by fuzzing (round 3): with
``.snakemake`` deleted a record replaced by an older file kept its old numbers ("up to date"),
and a second run started beside a first deleted the first's temporary files (a traceback).
"""

import os
import shutil
import subprocess
import time

import pytest
from workflow_project import copy_project, rows, run, small

pytestmark = pytest.mark.slow


def _flap(proj, run_id):
    table = rows(proj / "data/processed/camp/test_points.csv")
    return next(r["flap_amplitude_deg"] for r in table if r["run_id"] == run_id)


def test_without_run_records_every_output_is_made_again(tmp_path):
    from smartrotor.pipeline.ingest import process_run

    proj = copy_project(tmp_path / "proj")
    small(proj / "data/raw/camp", 1, n=2)
    small(tmp_path / "other", 7, n=2)          # the same layout, other signals
    assert run(proj).returncode == 0
    before = _flap(proj, "p1")
    # Snakemake's records gone, the record replaced by another with an older time
    shutil.rmtree(proj / ".snakemake")
    target = proj / "data/raw/camp/records/p1.lvm"
    shutil.copyfile(tmp_path / "other/records/p1.lvm", target)
    old = time.time() - 86400
    os.utime(target, (old, old))
    res = run(proj)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "no record of earlier runs" in res.stdout
    # the reference: the replaced record through the per-record ingest alone
    ref = process_run(proj / "data/raw/camp", "p1", tmp_path / "p1.h5", tmp_path / "p1.json")
    assert float(_flap(proj, "p1")) == pytest.approx(ref["results"]["flap_amplitude_deg"],
                                                     rel=1e-9)   # CSV: 10 digits
    assert _flap(proj, "p1") != before
    # with the records back, nothing is made again but a deleted output, and what depends on
    # it (found in session 13: Snakemake left a deleted identified.csv alone, "up to date",
    # the summary without the values); an unchanged project being up to date is in
    # test_batch.py
    identified = proj / "data/processed/camp/identified.csv"
    before = identified.read_bytes()
    identified.unlink()
    res = run(proj)
    assert res.returncode == 0 and "no record of earlier runs" not in res.stdout
    assert "up to date" not in res.stdout and "records ingested" not in res.stdout, res.stdout
    assert identified.read_bytes() == before


def test_a_run_beside_a_run_in_progress_stops_and_touches_nothing(tmp_path):
    proj = copy_project(tmp_path / "proj")
    small(proj / "data/raw/camp", 1)
    locks = proj / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("held\n")
    tmp = proj / "data/processed/camp/.test_points.csv.abc.tmp"
    tmp.parent.mkdir(parents=True)
    tmp.write_text("a write in progress\n")
    # a process called snakemake working in the folder (the first run)
    live = subprocess.Popen(["bash", "-c", "exec -a snakemake sleep 60"], cwd=proj)
    try:
        time.sleep(0.3)
        res = run(proj)
    finally:
        live.kill()
        live.wait()
    assert res.returncode == 2
    assert "another run is in progress" in res.stderr
    assert tmp.is_file() and (locks / "0.input.lock").is_file()
    assert not (proj / "data/processed/logs").exists()
    # (the first run gone, the next removes its lock and resumes: test_batch_resume.py)
