"""Timings of the per-record signal processing (run with --benchmark-enable)."""

import numpy as np

from smartrotor.signal import harmonics as hm
from smartrotor.signal.damping import ringdown


def _rotor(fs=5000.0, rpm=900.0, revs=60.3):
    f = rpm / 60
    t = np.arange(int(revs / f * fs)) / fs
    psi = 2 * np.pi * f * t
    y = np.cos(psi) + 0.3 * np.cos(4 * psi) + 0.01 * np.random.default_rng(0).standard_normal(
        t.size)
    pulse = np.where((psi % (2 * np.pi)) < 0.2, 5.0, 0.0)
    return t, y, pulse, fs


def test_bench_pulse_and_nrev(benchmark):
    _, y, pulse, fs = _rotor()

    def work():
        e = hm.pulse_edges(pulse, fs)
        return hm.nrev_harmonics(y, fs, e)

    h = benchmark(work)
    assert abs(h.amplitude[3] - 0.3) < 0.003


def test_bench_tone(benchmark):
    t, y, pulse, fs = _rotor()
    e = hm.pulse_edges(pulse, fs)
    y = y + 0.5 * np.cos(2 * np.pi * 10.0 * t)
    tone = benchmark(hm.tone, y, fs, 10.0, e)
    assert abs(tone.amplitude - 0.5) < 0.005


def test_bench_ringdown(benchmark):
    fs, zeta, fn = 2000.0, 0.05, 20.0
    wn = 2 * np.pi * fn
    t = np.arange(int(3.0 * fs)) / fs
    y = np.exp(-zeta * wn * t) * np.cos(wn * np.sqrt(1 - zeta**2) * t)
    y += 0.005 * np.random.default_rng(0).standard_normal(t.size)
    r = benchmark(ringdown, y, fs)
    assert abs(r.zeta / zeta - 1) < 0.1
