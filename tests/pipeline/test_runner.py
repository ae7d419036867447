"""The runner's reading of Snakemake's output (smartrotor.pipeline.runner.Progress).

Reference: lines as Snakemake 8 prints them (copied from run logs): a job that could not even be
planned is an error, not "up to date", even when Snakemake exits 0 under ``--keep-going``.
"""

import io
from pathlib import Path

from smartrotor.pipeline.runner import Progress

PLANNING = (
    'PeriodicWildcardError in rule ingest_record in file "/p/workflow/rules/ingest.smk", '
    "line 32:\n"
    "The value AAAAAAAAA in wildcard run_id is periodically repeated (run_AAAA). This would "
    "lead to an infinite recursion.\n"
    "Nothing to be done (all requested files are present and up to date).\n")


def _feed(text):
    progress = Progress(io.StringIO())
    for line in text.splitlines(keepends=True):
        progress.feed(line)
    return progress


def test_a_job_that_cannot_be_planned_is_an_error():
    progress = _feed(PLANNING)
    assert progress.errors == ["ingest_record (PeriodicWildcardError)"]


def test_finished_jobs_and_failed_rules_are_counted():
    progress = _feed("Job stats:\njob count\n--- ---\ningest_record 2\ntotal 2\n"
                     "Finished jobid: 3 (Rule: ingest_record)\n"
                     "Error in rule ingest_record:\n")
    assert progress.total == {"ingest_record": 2} and progress.done == {"ingest_record": 1}
    assert progress.errors == ["ingest_record"] and not progress.nothing_to_do


# --- outputs the run cannot vouch for, and outputs it cannot write -------------------------

import json  # noqa: E402
import shutil  # noqa: E402

from smartrotor.pipeline import runner  # noqa: E402
from smartrotor.pipeline.campaigns import Layout, campaign_table  # noqa: E402


def _project(tmp_path, campaign, monkeypatch):
    """A project root in tmp_path holding the conftest campaign as data/raw/camp."""
    raw = tmp_path / "proj" / "data" / "raw"
    raw.mkdir(parents=True)
    shutil.copytree(campaign, raw / "camp")
    monkeypatch.chdir(tmp_path / "proj")
    return Path("."), Layout("data/raw", "data/processed", "reports")


def _record(root, path):
    """Write Snakemake's metadata record for ``path`` (as a run that made it would)."""
    rec = runner.metadata_record(root, path)
    rec.parent.mkdir(parents=True, exist_ok=True)
    rec.write_text("{}")


def test_outputs_without_a_snakemake_record_or_unreadable_are_made_again(
        tmp_path, campaign, monkeypatch):
    """A processed folder copied in beside a renamed campaign kept the numbers of the records
    it was made from (Snakemake compares a raw file's stamp only with its own record of the
    job); a truncated HDF5 record stopped identification with a traceback."""
    root, layout = _project(tmp_path, campaign, monkeypatch)
    records = layout.out("camp") / "records"
    records.mkdir(parents=True)
    good_summary = records / "rd1.json"
    good_summary.write_text(json.dumps({"status": "ok", "results": {}}))
    old_layout = records / "rd2.json"
    old_layout.write_text(json.dumps({"run_id": "rd2"}))          # no status
    truncated = records / "rd1.h5"
    truncated.write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 40)
    copied_in = layout.test_points("camp")
    copied_in.write_text("run_id\n")
    for path in (good_summary, old_layout, truncated):
        _record(root, path)
    found = dict(runner.outputs_to_remake(root, layout, campaign_table(layout.raw)))
    assert set(found) == {old_layout, truncated, copied_in}
    assert "no record of how it was made" in found[copied_in]
    assert "unreadable" in found[truncated] and "layout" in found[old_layout]


def test_metadata_record_matches_snakemakes_own_naming(tmp_path):
    """The runner finds Snakemake's record of an output where Snakemake writes it (its private
    naming: a change in Snakemake fails here, not silently in every run)."""
    from snakemake.persistence.file import FilePersistence

    meta = tmp_path / ".snakemake" / "metadata"
    meta.mkdir(parents=True)
    persistence = FilePersistence.__new__(FilePersistence)
    persistence._max_len = None
    for path in ("data/processed/camp/records/r1.h5",
                 "data/processed/" + "c" * 300 + "/records/r.json"):
        assert runner.metadata_record(tmp_path, path) == \
            Path(persistence._record_path(str(meta), path))


def test_read_only_outputs_stop_the_run_before_anything_is_touched(
        tmp_path, campaign, monkeypatch, capsys):
    """A read-only reports/ was a Snakemake ProtectedOutputException called an internal error
    (exit 1), a read-only data/processed a traceback opening the run log."""
    root, layout = _project(tmp_path, campaign, monkeypatch)
    (root / "Snakefile").write_text("")
    (root / "config").mkdir()
    (root / "config" / "config.yaml").write_text(
        "raw_dir: data/raw\nprocessed_dir: data/processed\nreports_dir: reports\n")
    layout.reports.mkdir()
    real = runner.os.access
    monkeypatch.setattr(runner.os, "access",
                        lambda p, mode: False if Path(p) == layout.reports else real(p, mode))
    assert runner.main([]) == 2
    err = capsys.readouterr().err
    assert "cannot write reports" in err and "nothing was run" in err
    assert not layout.processed.exists()              # not even the log folder


def test_standard_output_goes_quiet_when_its_reader_leaves():
    # `make run | head`: once the reader has closed the pipe, writing raises BrokenPipeError;
    # the runner's stdout swallows it (and every later line) so that the run goes on to its
    # end instead of dying with a traceback while Snakemake works on
    import os

    from smartrotor.pipeline.runner import _PipeSafe

    read_end, write_end = os.pipe()
    stream = os.fdopen(write_end, "w", buffering=1)
    safe = _PipeSafe(stream)
    safe.write("first line\n")
    assert os.read(read_end, 100) == b"first line\n"
    os.close(read_end)                          # the reader leaves
    for _ in range(3):
        assert safe.write("x" * 100 + "\n") == 101
        safe.flush()
    assert safe._gone                           # the pipe did break, and was noticed
    stream.close()                              # no error at the close either
