"""n/rev harmonics, rotor speed and tones against synthetic records with known truth.

Reference: the closed-form signals written into the records (amplitudes, phases, rotor speed),
in all three file formats, with non-integer revolutions and 1/rev trigger jitter; §10's
numbers (rectangular FFT over 35.55 revolutions is off by 30 %) as the pitfall avoided.
"""

import numpy as np
import pytest

from smartrotor.errors import InputError
from smartrotor.records.registry import read_record
from smartrotor.signal import harmonics as hm

TRUE = {1: (1.0, 20.0), 2: (0.3, -60.0), 4: (0.5, 135.0), 7: (0.2, 10.0), 10: (0.1, -120.0)}


def rotor_record(rpm=900.0, revs=35.55, fs=5000.0, jitter=0.005, noise=0.005, seed=0,
                 edge_phase=0.1):
    """Channels y = Σ A_n cos(nψ + φ_n) with ψ = 0 at the pulse edges, and a jittered pulse."""
    rng = np.random.default_rng(seed)
    f = rpm / 60.0
    t = np.arange(int(revs / f * fs)) / fs
    psi = 2 * np.pi * f * (t - edge_phase / f)
    y = 0.2 + sum(a * np.cos(n * psi + np.radians(p)) for n, (a, p) in TRUE.items())
    y = y + noise * rng.standard_normal(t.size)
    edges = (np.arange(-1, revs + 1) + edge_phase) / f
    edges = edges + rng.normal(0, jitter / f, edges.size)
    pulse = np.zeros_like(t)
    for e in edges:
        pulse[(t >= e) & (t < e + 0.04 / f)] = 5.0
    pulse += 0.02 * rng.standard_normal(t.size)
    return t, {"flap": y, "pulse": pulse}


@pytest.mark.parametrize("fmt", ["tdms", "lvm", "csv"])
@pytest.mark.parametrize("rpm,revs", [(900.0, 35.55), (2000.0, 61.3), (600.0, 20.8)])
def test_nrev_amplitudes_and_rpm_in_every_format(write_record, fmt, rpm, revs):
    _, ch = rotor_record(rpm=rpm, revs=revs, seed=int(rpm))
    rec = read_record(write_record(fmt, ch, 5000.0))
    edges = hm.pulse_edges(rec.channel("pulse"), rec.sample_rate_hz)
    h = hm.nrev_harmonics(rec.channel("flap"), rec.sample_rate_hz, edges)
    assert h.rpm == pytest.approx(rpm, rel=1e-3)
    for n, (a, p) in TRUE.items():
        assert h.amplitude[n - 1] == pytest.approx(a, rel=0.01), n
        # phase: a jitter of 0.5 % of a period per edge leaves the mean azimuth uncertain by
        # about 2π·0.005/√K rad (K revolutions); at n/rev times n — 3σ is below 1° per harmonic
        assert hm.wrap_deg(h.phase_deg[n - 1] - p) == pytest.approx(0.0, abs=1.0 * n), n
    others = [h.amplitude[n - 1] for n in range(1, 11) if n not in TRUE]
    assert max(others) < 0.01
    assert h.mean == pytest.approx(0.2, abs=0.005)


def test_edges_subsample_and_polarity():
    fs, f = 1000.0, 13.7
    t = np.arange(5000) / fs
    edges_true = np.arange(0.01, 5.0, 1 / f)
    pulse = np.ones_like(t) * 5.0
    for e in edges_true:  # active-low pulse
        pulse[(t >= e) & (t < e + 0.004)] = 0.0
    # falling edge of an active-low pulse = rising edge of the inverted signal
    found = hm.pulse_edges(pulse, fs)
    assert found.size == edges_true.size
    assert np.max(np.abs(found - edges_true)) < 1.0 / fs


def test_no_pulse_returns_empty():
    rng = np.random.default_rng(0)
    assert hm.pulse_edges(0.01 * rng.standard_normal(2000), 1000.0).size == 0
    with pytest.raises(InputError):
        hm.nrev_harmonics(np.zeros(100), 1000.0, np.array([0.01]))


def test_tone_not_a_whole_harmonic_rejects_rotor_harmonics():
    # vacuum-chamber case: 10 Hz excitation at 2000 rpm (33.3 Hz/rev), strong 1/rev and 2/rev
    fs, rpm = 5000.0, 2000.0
    t, ch = rotor_record(rpm=rpm, revs=70.4, fs=fs, seed=3)
    y = ch["flap"] + 0.7 * np.cos(2 * np.pi * 10.0 * t + np.radians(-40.0))
    edges = hm.pulse_edges(ch["pulse"], fs)
    tone = hm.tone(y, fs, 10.0, edges)
    assert tone.amplitude == pytest.approx(0.7, rel=0.01)
    assert tone.phase_deg == pytest.approx(-40.0, abs=1.0)


def test_tone_at_zero_rpm_and_drive_frequency():
    fs = 2000.0
    t = np.arange(int(3.33 * fs)) / fs
    rng = np.random.default_rng(1)
    drive = 134.0 * np.sin(2 * np.pi * 10.02 * t) + rng.normal(0, 0.5, t.size)
    flap = 0.17 * np.sin(2 * np.pi * 10.02 * t - np.radians(25.0)) + rng.normal(0, 1e-3, t.size)
    f = hm.dominant_frequency(drive, fs)
    assert f == pytest.approx(10.02, rel=1e-4)
    d, fl = hm.tone(drive, fs, f), hm.tone(flap, fs, f)
    assert fl.amplitude == pytest.approx(0.17, rel=0.01)
    assert hm.wrap_deg(fl.phase_deg - d.phase_deg) == pytest.approx(-25.0, abs=0.5)


def test_smooth_edges_keeps_a_speed_ramp():
    k = np.arange(100)
    edges = 0.05 * k + 1e-5 * k**2  # accelerating rotor, no jitter
    assert np.allclose(hm.smooth_edges(edges), edges, atol=1e-12)


def test_wrap_deg():
    assert hm.wrap_deg(190.0) == pytest.approx(-170.0)
    assert hm.wrap_deg(-180.0) == 180.0


@pytest.mark.parametrize("f", [250.0, 1000.0 / 3, 200.0, 499.0])
def test_tone_at_a_fraction_of_the_sample_rate_keeps_its_amplitude(f):
    """Found by fuzzing: at fs/4 the 3rd overtone (fs/3: the 2nd) aliases onto the tone, and
    the fit split the line between two equal columns (amplitude halved, status ok).
    Reference: the synthetic signal's own amplitude 2, phase 0.5 rad and mean 1."""
    from smartrotor.signal.harmonics import tone

    fs = 1000.0
    t = np.arange(4000) / fs
    y = 2.0 * np.cos(2 * np.pi * f * t + 0.5) + 1.0
    r = tone(y, fs, f)
    assert r.amplitude == pytest.approx(2.0, rel=1e-6)
    assert r.mean == pytest.approx(1.0, abs=1e-6)
    assert r.phase_deg == pytest.approx(np.degrees(0.5), abs=1e-4)


@pytest.mark.parametrize("f", [500.0, 600.0, 1000.0])
def test_tone_at_or_beyond_nyquist_is_refused(f):
    from smartrotor.errors import InputError
    from smartrotor.signal.harmonics import tone

    t = np.arange(4000) / 1000.0
    with pytest.raises(InputError, match="Nyquist"):
        tone(np.cos(2 * np.pi * f * t + 0.3), 1000.0, f)


@pytest.mark.parametrize("spike", [0.0, 6.0, 50.0])
@pytest.mark.parametrize("active_low", [False, True])
@pytest.mark.parametrize("width_deg", [0.5, 5.0, 90.0, 175.0])
def test_pulses_of_any_width_and_polarity_are_found(active_low, width_deg, spike):
    """Found by fuzzing: an active-low pulse under 7° wide (an open-collector Hall sensor) gave
    1475 'edges' in 60 revs; an active-high one under 0.2 % of a rev was 'missing'; and in
    review: one spike sample must not hide the train. Reference: the edge times the train was
    built with (900 rpm, 60 revolutions)."""
    fs, rpm = 20000.0, 900.0
    period = 60.0 / rpm
    t = np.arange(int(60 * period * fs)) / fs
    phase = (t / period) % 1.0
    high = phase < width_deg / 360.0
    y = np.where(high, 5.0, 0.0) + 0.01 * np.random.default_rng(2).standard_normal(t.size)
    if active_low:
        y = 5.0 - y
    # one spike sample between pulses, away from the pulse level (one towards it would be a
    # pulse of its own)
    y[int(12.5 * period * fs)] += -abs(spike) if not active_low else abs(spike)
    edges = hm.pulse_edges(y, fs)
    assert edges.size == 59               # the first pulse starts at t = 0: no rising edge
    assert hm.rotor_speed_rpm(edges) == pytest.approx(rpm, rel=1e-4)
    # the start of each pulse (the falling edge of an active-low one), within two samples
    offset = (edges + 0.5 * period) % period - 0.5 * period
    assert np.abs(offset).max() < 2.0 / fs


@pytest.mark.parametrize("f", [333.36, 250.05])
def test_an_overtone_aliasing_near_the_tone_is_still_fitted(f):
    """Found in review: an overtone aliased 0.3 bin from the tone was left out and its content
    biased the tone by 23 %. Reference: the signal's own tone (amplitude 1, phase 0.2 rad)
    beside 30 % and 20 % second and third harmonics, no noise."""
    from smartrotor.signal.harmonics import tone

    fs = 1000.0
    t = np.arange(4000) / fs
    w = 2 * np.pi * f * t
    y = np.cos(w + 0.2) + 0.3 * np.cos(2 * w + 1.0) + 0.2 * np.cos(3 * w - 0.5)
    r = tone(y, fs, f)
    assert r.amplitude == pytest.approx(1.0, rel=1e-6)
    assert r.phase_deg == pytest.approx(np.degrees(0.2), abs=1e-4)
