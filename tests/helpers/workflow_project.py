"""Helpers of the workflow tests: a scratch copy of the project, the runner, small campaigns.

On ``sys.path`` through ``pythonpath`` in pyproject.toml, so that the workflow tests can sit in
several files (pytest-xdist runs each file on one worker).
"""

import csv
import os
import shutil
import subprocess
import sys
from pathlib import Path

from smartrotor.rig.sensors import make_campaign

ROOT = Path(__file__).resolve().parents[2]
PY = sys.executable
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def copy_project(dest: Path) -> Path:
    """The workflow, configuration and package beside an empty data/raw (no bundled data)."""
    dest.mkdir(parents=True, exist_ok=True)
    for item in ("Snakefile", "workflow", "config"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dest / item)
    (dest / "data" / "raw").mkdir(parents=True)
    return dest


def env() -> dict:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def run(project: Path, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    return subprocess.run([PY, "-m", "smartrotor.pipeline.runner", "--cores", "2", *args],
                          cwd=project, env=env(), capture_output=True, text=True,
                          timeout=timeout)


def small(folder: Path, seed: int, n: int = 3) -> None:
    """A campaign of n responses at 0 rpm (no friction: cheap) and two ring-downs."""
    responses = [dict(run_id=f"p{i}", file=f"records/p{i}.{('tdms', 'lvm', 'csv')[i % 3]}",
                      series="bench-sweep", rpm=0, excitation_hz=20.0 + 10 * i,
                      voltage_rms=60.0) for i in range(n)]
    ringdowns = [dict(run_id=f"rd{i}", file=f"records/rd{i}.csv", series="rd", zeta=0.2,
                      fn_hz=70.0) for i in range(2)]
    make_campaign(folder, responses, ringdowns, fs=1000.0, duration=2.0, seed=seed)


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf8")
    assert old in text, (path, old)
    path.write_text(text.replace(old, new, 1), encoding="utf8")


def rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf8") as handle:
        return list(csv.DictReader(handle))


def planned_jobs(proj: Path) -> dict[str, int]:
    res = subprocess.run([SNAKEMAKE, "--dry-run", "--cores", "2", "--rerun-triggers", "mtime",
                          "params", "input", "code"], cwd=proj, env=env(), capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-2000:]
    jobs: dict[str, int] = {}
    text = res.stdout + res.stderr
    if "Job stats:" not in text:
        return jobs
    table = text.split("Job stats:")[1].split("total")[0].splitlines()[3:]
    for line in table:
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            jobs[parts[0]] = int(parts[1])
    return jobs
