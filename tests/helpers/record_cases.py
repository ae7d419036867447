"""Helpers of the per-record gate tests: run a record through the pipeline, edit its inputs.

On ``sys.path`` through ``pythonpath`` in pyproject.toml (shared by tests/records/test_gates.py
and test_corrupt_inputs.py).
"""

from smartrotor.pipeline.ingest import process_run
from smartrotor.records.registry import read_record


def run(campaign, tmp_path, run_id):
    """Process one run of ``campaign`` into ``tmp_path``; return its summary."""
    return process_run(campaign, run_id, tmp_path / f"{run_id}.h5", tmp_path / f"{run_id}.json")


def channels(path):
    """Raw channels of a record by channel name, and its sample rate [Hz]."""
    rec = read_record(path)
    return {k.rsplit("/", 1)[-1]: v.copy() for k, v in rec.channels.items()}, rec.sample_rate_hz


def edit(path, old, new):
    """Replace the first ``old`` in a text file by ``new`` (``old`` must be there)."""
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def failed(summary, *words):
    """Assert a failed record whose error names every one of ``words``."""
    assert summary["status"] == "failed", summary
    for w in words:
        assert w in summary["error"], (w, summary["error"])
