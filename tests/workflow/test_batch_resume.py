"""The workflow killed with SIGKILL and resumed (slow): the tables equal a clean run's.

Reference: the contract of the workflow issue -- an interrupted run resumes by rerunning it.
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from workflow_project import PY, copy_project, edit, env, run, small

pytestmark = pytest.mark.slow


def _tables(proj: Path) -> dict[str, bytes]:
    out = {}
    for path in sorted((proj / "data" / "processed").rglob("*")):
        if path.suffix in (".csv",) or (path.suffix == ".json" and path.parent.name == "records"):
            out[str(path.relative_to(proj))] = path.read_bytes()
    return out


def _kill_when(proj: Path, marker: str, timeout: float = 600.0) -> None:
    """Start the runner, SIGKILL its whole process group once its log shows ``marker``."""
    import signal
    import time

    proc = subprocess.Popen([PY, "-m", "smartrotor.pipeline.runner", "--cores", "2"], cwd=proj,
                            env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    logs = proj / "data" / "processed" / "logs"
    started = time.time() - 0.5
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < timeout:
            found = sorted(logs.glob("run-*.log"), key=lambda p: p.stat().st_mtime) \
                if logs.is_dir() else []
            new = [p for p in found if p.stat().st_mtime >= started]
            if new and marker in new[-1].read_text(encoding="utf8", errors="ignore"):
                break
            if proc.poll() is not None:
                pytest.fail(f"the run ended before {marker!r} appeared in its log")
            time.sleep(0.05)
        else:
            pytest.fail(f"{marker!r} never appeared in the run's log")
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def test_resume_after_sigkill_gives_a_clean_runs_tables(tmp_path):
    """Killed during ingest, resumed; then killed during identification, resumed."""
    raw = tmp_path / "raw-copy"
    # three responses (TDMS, LVM, CSV) at 0 rpm and two ring-downs: every rule runs, and the
    # model without friction keeps the five runs of the workflow cheap
    small(raw / "rig", seed=3)
    # the campaign's own rotor file: touching it reruns the identification (and the model)
    from smartrotor.config import resolve_rotor_path

    shutil.copy(resolve_rotor_path("froude"), raw / "rig" / "rotor.yaml")
    edit(raw / "rig" / "campaign.yaml", "rotor: froude", "rotor: rotor.yaml")
    clean = copy_project(tmp_path / "clean")
    shutil.rmtree(clean / "data/raw")
    shutil.copytree(raw, clean / "data/raw")
    assert run(clean).returncode == 0
    killed = copy_project(tmp_path / "killed")
    shutil.rmtree(killed / "data/raw")
    shutil.copytree(raw, killed / "data/raw")
    # the second time, the identification and what follows it are to be done again (deleting
    # them: Snakemake reruns on content, not on a touched file's time)
    out = "data/processed/rig/"
    downstream = (out + "identified.csv", out + "identification_points.csv",
                  out + "predictions.csv", out + "model_curves.csv",
                  "data/processed/identified_parameters.csv", "reports/rig.html",
                  "reports/index.html")
    for marker, redo in (("rule ingest_record:", ()), ("rule identify_campaign:", downstream)):
        for path in redo:
            (killed / path).unlink()
        _kill_when(killed, marker)
        again = run(killed)
        out = again.stdout + again.stderr
        assert again.returncode == 0, (marker, out[-3000:])
        assert "Traceback" not in out
        assert _tables(killed) == _tables(clean), marker
