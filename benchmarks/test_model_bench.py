"""Benchmarks of the coupled model (run with `make bench`): the rows of issue #17.

| row | benchmark | goal |
|---|---|---|
| Mach hover 4/rev, 3:1 bias, bearing friction | test_predict_default_with_friction | <= 2 ms |
| Froude hover 3/rev, 6 deg, friction (branch switch) | test_predict_froude_hover_3rev | <= 2 ms |
| Mach vacuum 2000 rpm, 10 Hz, no bearing (sticking) | test_predict_sticking_flap | <= 4 ms |
| linear prediction (0 rpm) | test_predict_linear_0rpm | <= 0.5 ms |
| 100-point sweep with friction, one process | test_sweep_100_points_with_friction | <= 1 s |
| `smartrotor --help` | test_cli_help | <= 0.5 s |

The predictions are repeated on the same Rotor (its assembled model and FET operators are
reused; the friction Newton iterations and everything after them are redone).  The time-marching
reference of the same system is timed once and its ratio to FET is printed at the end of the
run (``benchmarks/conftest.py``).
"""

import itertools
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pytest

from smartrotor.config import load_rotor
from smartrotor.physics.condition import Overrides, operating_point
from smartrotor.physics.coupled import assemble
from smartrotor.physics.model import ModelCache, predict, predict_sweep
from smartrotor.physics.solve.fet import FetWorkspace, solve_periodic
from smartrotor.physics.solve.marching import solve_marching

warnings.simplefilter("ignore", RuntimeWarning)
ROOT = Path(__file__).resolve().parents[1]


def point(rotor, *args, **kw):
    """The condition of a test point given in run-sheet units (no overrides)."""
    condition, overrides = operating_point(rotor, *args, **kw)
    assert overrides == Overrides()
    return condition


@pytest.fixture(scope="module")
def mach():
    return load_rotor("mach")


@pytest.fixture(scope="module")
def froude():
    return load_rotor("froude")


def repeated(benchmark, func, *args, **kwargs):
    """Benchmark ``func(*args, **kwargs)`` repeated on a warm Rotor.

    One call first assembles the model and factorises its operators (kept on the Rotor), so
    that pytest-benchmark's calibration -- which sets the number of rounds from one timed call
    -- sees a repeated prediction, not a cold one (otherwise it runs only its minimum of 5
    rounds).
    """
    func(*args, **kwargs)
    return benchmark(func, *args, **kwargs)


# ---- the rows of the issue

def test_predict_default_with_friction(benchmark, mach):
    """Mach hover 4/rev with the thrust bearing (Coulomb friction, mesh refinement 8-16-32).

    Repeated calls on the same Rotor reuse its assembled matrices and factorised FET operators
    (the module cache of ``predict``); the Newton solution of the friction is redone each time
    (it starts from the previous one and is polished to round-off).
    """
    repeated(benchmark, predict, mach, rpm=2000, harmonic=4, collective_deg=6, ac_bias=3)


def test_predict_froude_hover_3rev(benchmark, froude):
    """Froude hover 900 rpm, 3/rev, 6 deg: the stable (asymmetric) periodic branch, 128 elements."""
    repeated(benchmark, predict, froude, rpm=900, harmonic=3, collective_deg=6)


def test_predict_sticking_flap(benchmark, mach):
    """Mach vacuum 2000 rpm, 10 Hz, no bearing: the flap sticks for much of the cycle (C9)."""
    repeated(benchmark, predict, mach, rpm=2000, excitation_hz=10, environment="vacuum",
             bearing=False, ac_bias=3)


def test_predict_linear_0rpm(benchmark, mach):
    """Mach at 0 rpm, 10 Hz, 3:1 bias: no friction (no centrifugal load), 8 x 5th order."""
    repeated(benchmark, predict, mach, rpm=0, excitation_hz=10, ac_bias=3)


def _friction_sweep_points() -> list[dict]:
    """The 100 points of the friction sweep: 1-5/rev x 20 voltages 10-95 V rms, hover, 6 deg."""
    volts = [10 + 85 * i / 19 for i in range(20)]
    return [dict(rpm=2000, harmonic=n, voltage_rms=v, collective_deg=6, ac_bias=3)
            for n in range(1, 6) for v in volts]


def test_sweep_100_points_with_friction(benchmark, mach):
    """100 points with the thrust-bearing friction: 1-5/rev at 20 voltages, hover, 6 deg."""
    points = _friction_sweep_points()
    benchmark.pedantic(predict_sweep, args=(mach, points), rounds=3, iterations=1)


def test_cli_help(benchmark):
    """`smartrotor --help` in a new interpreter (start-up and imports included)."""
    cmd = [sys.executable, "-m", "smartrotor.cli.main", "--help"]
    benchmark.pedantic(subprocess.run, args=(cmd,),
                       kwargs=dict(cwd=ROOT, capture_output=True, check=True), rounds=7,
                       iterations=1, warmup_rounds=1)


# ---- around the rows

def test_predict_default_with_friction_new_drive(benchmark, mach):
    """As the first row, but each call drives at another voltage (45, 50, ... 95 V, cycled).

    The friction iterations then start from the previous voltage's solution, as in a sweep.
    """
    volts = itertools.cycle(range(45, 100, 5))
    repeated(benchmark, lambda: predict(mach, rpm=2000, harmonic=4, collective_deg=6, ac_bias=3,
                                        voltage_rms=next(volts)))


def test_predict_default_with_friction_cold(benchmark, mach):
    """As the first row with an empty cache: assembly, trim, modes and factorisations included."""
    benchmark(lambda: predict(mach, rpm=2000, harmonic=4, collective_deg=6, ac_bias=3,
                              cache=ModelCache()))


def test_predict_linear_2000rpm(benchmark, mach):
    """Mach hover 4/rev, no friction (mu = 0): aerodynamic states, 8 x 5th order."""
    repeated(benchmark, predict, mach, rpm=2000, harmonic=4, collective_deg=6, mu=0)


def test_predict_froude_hover_with_friction(benchmark, froude):
    """Froude hover 900 rpm, 2/rev: unbalanced flap, hinge-pin friction (64 time elements)."""
    repeated(benchmark, predict, froude, rpm=900, harmonic=2)


def test_sweep_100_points(benchmark, mach):
    """100-point frequency sweep at 2000 rpm in vacuum (no friction)."""
    points = [dict(rpm=2000, excitation_hz=f, environment="vacuum", mu=0) for f in range(5, 105)]
    benchmark.pedantic(predict_sweep, args=(mach, points), rounds=3, iterations=1)


def test_sweep_100_points_with_friction_2_jobs(benchmark, mach):
    """The friction sweep on two worker processes (``n_jobs=2``)."""
    points = _friction_sweep_points()
    benchmark.pedantic(predict_sweep, args=(mach, points), kwargs=dict(n_jobs=2), rounds=3,
                       iterations=1)


# ---- FET against the time-marching reference on one system

@pytest.fixture(scope="module")
def mach_hover_system(mach):
    return assemble(mach, point(mach, 2000, harmonic=4, collective_deg=6)).system


def test_fet_vs_marching_same_system(benchmark, mach_hover_system):
    """FET solve alone, cold (operators built each call), the system of the marching row."""
    benchmark(solve_periodic, mach_hover_system)


def test_fet_warm_same_system(benchmark, mach_hover_system):
    """FET solve alone with a workspace kept between calls (as ``predict`` does)."""
    workspace = FetWorkspace()
    benchmark(solve_periodic, mach_hover_system, workspace=workspace)


def test_marching_reference(benchmark, mach_hover_system, marching_ratio):
    """Time-marching reference on the same system (Radau to a periodic state)."""
    system = mach_hover_system
    eps = solve_periodic(system).friction_eps
    fet_times = []
    for _ in range(20):
        t0 = time.perf_counter()
        solve_periodic(system)
        fet_times.append(time.perf_counter() - t0)
    benchmark.pedantic(solve_marching, args=(system,),
                       kwargs=dict(friction_eps=eps, rtol=1e-8, atol=1e-12,
                                   periodic_tol=1e-6), rounds=1, iterations=1)
    fet = sorted(fet_times)[len(fet_times) // 2]
    marching = benchmark.stats.stats.median
    marching_ratio["time marching / FET (cold solve, same system)"] = (marching, fet)
