"""`snakemake` on the repository workflow writes reports/index.html (runs in a temp copy)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_snakemake_writes_index(tmp_path):
    for item in ("Snakefile", "workflow", "config"):
        src = ROOT / item
        if src.is_dir():
            shutil.copytree(src, tmp_path / item)
        else:
            shutil.copy(src, tmp_path / item)
    (tmp_path / "data" / "raw").mkdir(parents=True)
    snakemake = Path(sys.executable).with_name("snakemake")
    result = subprocess.run([str(snakemake), "--cores", "1", "--quiet"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    page = (tmp_path / "reports" / "index.html").read_text()
    assert "rotor.radius" in page and "froude" in page and "mach" in page
    again = subprocess.run([str(snakemake), "--cores", "1", "--dry-run", "--quiet"],
                           cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert "Nothing to be done" in again.stdout + again.stderr
