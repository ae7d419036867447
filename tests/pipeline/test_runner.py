"""The runner's reading of Snakemake's output (smartrotor.pipeline.runner.Progress).

Reference: lines as Snakemake 8 prints them (copied from run logs): a job that could not even be
planned is an error, not "up to date", even when Snakemake exits 0 under ``--keep-going``.
"""

import io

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
