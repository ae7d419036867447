"""Start-up of the command line and of the model: ``smartrotor --help`` and the model stay light.

Reference: the interpreter's own table of loaded modules (``sys.modules``), read in a fresh
process after it ran the command's entry point exactly as ``python -m smartrotor.cli.main`` does.
A module-presence check, not a timing (timings live in ``benchmarks/``): the help must not pull
in the signal-processing, plotting, HDF5 or workflow libraries, which cost about a second of
start-up and are needed by no parser.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("scipy.signal", "matplotlib", "h5py", "snakemake")
# nor do the parsers need the numerical or configuration libraries (0.2 s of the help's 0.4 s)
NUMERICAL = {"numpy", "scipy", "yaml", "pint", "pandas"}

# run the entry point as `python -m` does, then list what is loaded (after a marker on stderr)
PROBE = """
import json, runpy, sys
sys.argv = ["smartrotor", *json.loads(sys.argv[1])]
status = 0
try:
    {run}
except SystemExit as exc:
    status = exc.code or 0
sys.stderr.write("\\nMODULES " + json.dumps(sorted(sys.modules)) + "\\n")
sys.exit(status)
"""
ENTRY = 'runpy.run_module("smartrotor.cli.main", run_name="__main__", alter_sys=True)'


def loaded_modules(*args: str, run: str = ENTRY) -> tuple[set[str], str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH")) if p)
    proc = subprocess.run([sys.executable, "-c", PROBE.format(run=run), json.dumps(args)],
                          capture_output=True, text=True, env=env, cwd=ROOT, timeout=120,
                          check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    marker = proc.stderr.rsplit("MODULES ", 1)[1]
    return set(json.loads(marker)), proc.stdout


def heavy(names: set[str]) -> list[str]:
    return sorted(n for n in names if any(n == h or n.startswith(h + ".") for h in HEAVY))


def test_help_imports_no_heavy_library():
    names, out = loaded_modules("--help")
    assert "usage: smartrotor" in out and "predict" in out
    assert heavy(names) == []
    assert not NUMERICAL & names
    # every subcommand's parser was built (their modules were imported)
    assert {"smartrotor.cli.predict_cmd", "smartrotor.cli.damping_cmd"} <= names


@pytest.mark.parametrize("command", ["config", "aero", "bender", "modes", "hover", "predict",
                                     "damping", "harmonics", "check", "identify"])
def test_subcommand_help_imports_no_heavy_library(command):
    names, out = loaded_modules(command, "--help")
    assert f"usage: smartrotor {command}" in out
    assert heavy(names) == []
    assert not NUMERICAL & names


def test_the_model_imports_no_heavy_library():
    # every prediction, identification and model-curve job of the workflow (and `smartrotor
    # predict`) imports these; scipy.signal (and the scipy.stats it pulls in) cost 1.4 s of each
    # job's start-up, scipy.integrate 0.3 s, though a FET prediction needs neither
    names, _ = loaded_modules(run="import smartrotor.physics.model, smartrotor.pipeline.identify")
    assert {"smartrotor.physics.coupled", "smartrotor.pipeline.identify"} <= names
    assert heavy(names) == []
    assert not {"scipy.stats", "scipy.integrate"} & names


def test_the_check_can_fail():
    # the same probe around an import that does load one lists it
    names, _ = loaded_modules(run="import scipy.signal")
    assert "scipy.signal" in heavy(names)
    assert "numpy" in names
