"""Damping from ring-downs against exact viscous decays and a time-marched friction oscillator.

References: the closed-form decay y = e^{-ζω_n t} cos(ω_d t) (truth ζ, ω_d = ω_n√(1−ζ²)); the
viscous+Coulomb oscillator integrated by scipy's solve_ivp (reference page §6); §9's pitfall of
fitting into the noise floor.
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from smartrotor.errors import InputError
from smartrotor.records.registry import read_record
from smartrotor.signal.damping import (
    coulomb_envelope_fit,
    matrix_pencil,
    moving_block,
    ringdown,
    zero_crossing_frequency,
    zeta_scatter,
)

_spec = importlib.util.spec_from_file_location("_sig_conftest", Path(__file__).with_name(
    "conftest.py"))
_conf = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("_sig_conftest", _conf)
_spec.loader.exec_module(_conf)
decay = _conf.decay

ZETAS = [0.03, 0.05, 0.1, 0.15, 0.2]


@pytest.mark.parametrize("fmt", ["tdms", "lvm", "csv"])
@pytest.mark.parametrize("zeta", ZETAS)
def test_ringdown_recovers_zeta_and_frequency_in_every_format(write_record, fmt, zeta):
    t, y, drive, fd = decay(zeta, noise=0.005, seed=int(zeta * 1000), offset=0.05)
    path = write_record(fmt, {"flap": y, "drive": drive}, 2000.0)
    rec = read_record(path)
    r = ringdown(rec.channel("flap"), rec.sample_rate_hz, drive=rec.channel("drive"))
    assert r.zeta == pytest.approx(zeta, rel=0.10)
    assert r.frequency_hz == pytest.approx(fd, rel=0.02)
    assert r.cross_check is not None
    assert r.cross_check.zeta == pytest.approx(r.zeta, rel=0.15)
    # block length a whole number of periods, fit window inside the decay
    periods = r.moving_block.block_length_s * r.frequency_hz
    assert abs(periods - round(periods)) < 0.05 * max(1, round(periods))
    assert r.moving_block.fit_start_s >= 0.25 - 0.1 / fd  # starts at the cut (0.25 s)


@pytest.mark.parametrize("zeta", ZETAS)
def test_ringdown_without_drive_channel(zeta):
    t, y, _, fd = decay(zeta, seed=3)
    r = ringdown(y, 2000.0)
    assert r.zeta == pytest.approx(zeta, rel=0.10)
    assert r.frequency_hz == pytest.approx(fd, rel=0.02)


def test_fit_stops_before_noise_floor():
    # §9: a whole record decaying to e^-10 with 5 % noise biased a naive fit to 0.61 of σ
    zeta = 0.05
    t, y, drive, fd = decay(zeta, noise=0.05, post_decays=10.0, seed=5)
    r = ringdown(y, 2000.0, drive=drive)
    assert r.zeta == pytest.approx(zeta, rel=0.10)
    sigma = zeta * 2 * np.pi * 20.0
    # the fit ends while the envelope is still well above the noise
    assert np.exp(-sigma * (r.moving_block.fit_end_s - 0.25)) > 5 * 0.05 / np.sqrt(
        r.moving_block.block_length_s * 2000.0)


def test_moving_block_noise_free_heavily_damped():
    # closed form: noise-free decay, ζ = 0.2, one-period blocks
    zeta = 0.2
    t, y, _, fd = decay(zeta, noise=1e-6, pre_s=0.0)
    for iterations in (0, 3):
        mb = moving_block(y, 2000.0, fd, 1e-6, block_periods=1, ripple_iterations=iterations)
        assert mb.zeta == pytest.approx(zeta, rel=0.005)


def test_zero_crossing_frequency_exact_for_decay():
    t, y, _, fd = decay(0.2, noise=0.0, pre_s=0.0, post_decays=4)
    assert zero_crossing_frequency(y, 2000.0, frequency_hz=fd) == pytest.approx(fd, rel=1e-4)


def test_matrix_pencil_noise_free():
    t, y, _, fd = decay(0.1, noise=0.0, pre_s=0.0, post_decays=5, offset=0.3)
    mp = matrix_pencil(y, 2000.0, fd)
    assert mp.zeta == pytest.approx(0.1, rel=1e-4)
    assert mp.frequency_hz == pytest.approx(fd, rel=1e-5)


def friction_oscillator(zeta, fc, fn=20.0, fs=2000.0, duration=4.0, x0=1.0):
    """x'' + 2ζω x' + ω² x + ω² fc sign(x') = 0 by solve_ivp, half cycle by half cycle.

    ``fc`` = F_c/k. Each half cycle has a constant friction sign; an event stops at ẋ = 0; the
    motion sticks when |x| <= fc at a turning point.
    """
    wn = 2 * np.pi * fn
    t = np.arange(int(duration * fs)) / fs
    out = np.zeros_like(t)
    sgn, tcur, x = -1.0, 0.0, x0
    while tcur < duration and abs(x) > fc:
        def rhs(_, q, sg=sgn):
            return [q[1], -2 * zeta * wn * q[1] - wn**2 * q[0] - wn**2 * fc * sg]

        def stop(_, q):
            return q[1]

        stop.terminal, stop.direction = True, -sgn
        sol = solve_ivp(rhs, [tcur, duration], [x, 0.0], events=stop, dense_output=True,
                        rtol=1e-10, atol=1e-12)
        tend = sol.t_events[0][0] if sol.t_events[0].size else duration
        m = (t >= tcur) & (t < tend)
        out[m] = sol.sol(t[m])[0]
        x, tcur, sgn = sol.sol(tend)[0], tend, -sgn
    out[t >= tcur] = x
    return t, out


@pytest.mark.parametrize("zeta,fc", [(0.02, 0.005), (0.03, 0.01), (0.05, 0.02), (0.1, 0.01)])
def test_coulomb_fit_separates_viscous_and_friction(zeta, fc):
    t, x = friction_oscillator(zeta, fc)
    y = x + 0.005 * np.random.default_rng(1).standard_normal(x.size)
    fit = coulomb_envelope_fit(y, 2000.0, 0.005)
    assert fit.zeta == pytest.approx(zeta, rel=0.10)
    assert fit.friction_amplitude == pytest.approx(fc, rel=0.10)
    # a pure exponential (moving block) reads an apparent ζ_eq > ζ (reference page §6)
    assert ringdown(y, 2000.0, n_bootstrap=0).zeta > 1.1 * zeta


def test_coulomb_fit_on_viscous_decay_finds_no_friction():
    t, y, _, _ = decay(0.05, noise=0.005, pre_s=0.0)
    fit = coulomb_envelope_fit(y, 2000.0, 0.005)
    assert fit.zeta == pytest.approx(0.05, rel=0.05)
    assert fit.friction_amplitude < 0.002


def test_bootstrap_scatter_matches_repeat_scatter():
    # the parametric bootstrap should describe the real scatter over independent repeats
    zs, boots = [], []
    for seed in range(12):
        _, y, d, _ = decay(0.1, noise=0.02, seed=100 + seed)
        r = ringdown(y, 2000.0, drive=d, n_bootstrap=20, seed=seed)
        zs.append(r.zeta)
        boots.append(r.zeta_std_bootstrap)
    mean, std, n = zeta_scatter(np.array(zs))
    assert n == 12 and mean == pytest.approx(0.1, rel=0.05)
    assert 0.4 < np.median(boots) / std < 2.5


def test_no_decay_is_an_input_error():
    t = np.arange(4000) / 2000.0
    with pytest.raises(InputError):
        ringdown(1e-3 * np.random.default_rng(0).standard_normal(t.size), 2000.0)


# --- viscous + Coulomb waveform fit, exact dead band, bootstrap (issue 13) -----------------

def test_coulomb_decay_is_the_time_marched_friction_oscillator():
    # reference: the solve_ivp event integration of x'' + 2ζωx' + ω²x + ω² fc sgn(x') = 0
    from smartrotor.signal.damping import coulomb_decay

    for zeta, fc in ((0.2, 0.05), (0.05, 0.01)):
        t, x = friction_oscillator(zeta, fc, duration=1.0)
        wd = 2 * np.pi * 20.0 * np.sqrt(1 - zeta**2)
        model = coulomb_decay(t, 0.0, 1.0, wd, zeta, fc, 0.0)
        assert np.max(np.abs(model - x)) < 1e-6


def test_envelope_dead_band_is_exact_at_heavy_damping():
    # reference: the turning points of the time-marched oscillator; the averaged
    # F_c/k = πb/(2ω_n) is 1.4 % off at ζ = 0.2, (b/s) tanh(sπ/2ω_d) is exact
    from smartrotor.signal.damping.coulomb import _dead_band

    zeta, fc = 0.2, 0.02
    t, x = friction_oscillator(zeta, fc, duration=0.5)
    wn = 2 * np.pi * 20.0
    wd = wn * np.sqrt(1 - zeta**2)
    s = zeta * wn
    q = np.exp(-s * np.pi / wd)
    beta = fc * (1 + q) / (1 - q)          # the envelope's b/s that the peaks lie on
    assert _dead_band(beta * s, s, wd) == pytest.approx(fc, rel=1e-12)
    assert np.pi * beta * s / (2 * wn) == pytest.approx(fc * 1.014, rel=2e-3)
    # the turning points of the reference lie on that envelope
    turning = np.concatenate([[0], np.flatnonzero(np.diff(np.sign(np.diff(x))) != 0) + 1])
    k = np.arange(turning.size)
    amp = np.abs(x[turning])
    moving = amp > fc
    expected = (1.0 + beta) * q**k - beta
    assert np.allclose(amp[moving][:4], expected[moving][:4], atol=2e-3)


@pytest.mark.parametrize("zeta,fc,fs", [(0.2, 0.04, 5000.0), (0.2, 0.06, 5000.0),
                                        (0.1, 0.02, 2000.0), (0.05, 0.01, 2000.0)])
def test_waveform_fit_separates_viscous_and_friction_in_few_cycles(zeta, fc, fs):
    # reference: the time-marched friction oscillator (ζ = 0.2 sticks after 3-5 half cycles,
    # too few for the peak envelope); the fit's own uncertainty must describe its error
    from smartrotor.signal.damping import coulomb_waveform_fit

    t, x = friction_oscillator(zeta, fc, fs=fs, duration=1.0)
    noise = 0.005
    y = x + noise * np.random.default_rng(2).standard_normal(x.size)
    fit = coulomb_waveform_fit(y, fs, noise)
    assert fit.method == "waveform" and fit.n_peaks >= 3
    assert abs(fit.zeta - zeta) < max(4 * fit.zeta_std, 1e-4)
    assert abs(fit.friction_amplitude - fc) < max(4 * fit.friction_amplitude_std, 1e-4)
    assert fit.zeta == pytest.approx(zeta, rel=0.03)
    assert fit.friction_amplitude == pytest.approx(fc, rel=0.05)
    assert fit.rms_residual == pytest.approx(noise, rel=0.1)


def test_waveform_fit_refuses_too_few_cycles():
    from smartrotor.signal.damping import coulomb_waveform_fit

    t, x = friction_oscillator(0.2, 0.3, fs=5000.0, duration=0.5)   # sticks after 1 swing
    with pytest.raises(InputError, match="too few cycles"):
        coulomb_waveform_fit(x + 1e-3 * np.random.default_rng(0).standard_normal(x.size),
                             5000.0, 1e-3)


def test_noise_free_record_does_not_chase_round_off():
    # a computed (noise-free) record: the noise floor is its round-off, not 1e-308
    zeta = 0.2
    t, y, drive, fd = decay(zeta, fn_hz=73.8, fs=1000.0, noise=0.0, post_decays=14)
    r = ringdown(y, 1000.0, drive=drive, n_bootstrap=0)
    assert r.zeta == pytest.approx(zeta, rel=2e-3)


def test_bootstrap_bias_and_spread_match_repeated_records():
    # reference: 40 independent noisy records of a known decay (ζ = 0.2 at 13.5 samples per
    # period, the rig's bench ring-down): their mean error is the estimator's bias, their
    # spread its uncertainty; the bootstrap of ONE record must estimate both (the records end
    # in noise, as a ring-down does, so the noise level is that of the record)
    from smartrotor.signal.damping import zeta_bootstrap

    zeta, fs, noise = 0.2, 1000.0, 0.012
    est = []
    for seed in range(40):
        _, y, d, _ = decay(zeta, fn_hz=73.8, fs=fs, noise=noise, seed=200 + seed,
                           post_decays=14)
        est.append(ringdown(y, fs, drive=d, n_bootstrap=0).zeta)
    bias, spread = np.mean(est) - zeta, np.std(est, ddof=1)
    _, y, d, _ = decay(zeta, fn_hz=73.8, fs=fs, noise=noise, seed=7, post_decays=14)
    b = zeta_bootstrap(y, fs, d, n=200, seed=1)
    assert b.n >= 190
    assert b.std == pytest.approx(spread, rel=0.35)
    # the two bias estimates agree within their Monte-Carlo errors
    assert abs(b.bias - bias) < 3 * np.hypot(spread / np.sqrt(40), b.std / np.sqrt(b.n))
    assert abs(b.zeta - b.bias - zeta) < 3 * b.std


@pytest.mark.parametrize("rate, word", [(0.0, "constant"), (-3.0, "grows"), (0.02, "by only")])
def test_ringdown_refuses_an_oscillation_that_does_not_decay(rate, word):
    # a driven (never cut) or self-excited oscillation: the moving block fits an exponential to
    # it anyway (zeta 4e-11 and -0.011 were reported as ok, session 11).  Reference: the
    # envelope exp(-rate t) of the signal itself
    fs, f = 2000.0, 20.0
    t = np.arange(int(4.0 * fs)) / fs
    drive = np.where(t < 0.25, np.sin(2 * np.pi * f * t), 0.0)
    y = np.exp(-rate * t) * np.cos(2 * np.pi * f * t)
    y = y + 0.002 * np.random.default_rng(1).standard_normal(t.size)
    with pytest.raises(InputError, match="no free decay") as info:
        ringdown(y, fs, drive=drive, n_bootstrap=0)
    assert word in str(info.value)


def test_lightly_damped_decay_is_still_accepted():
    # zeta = 0.005 at 20 Hz over the record: the amplitude falls by 99.8 %, well past the 10 %
    # the decay test asks; the moving block recovers zeta
    t, y, drive, fd = decay(0.005, noise=0.002, seed=5, post_decays=6.0)
    r = ringdown(y, 2000.0, drive=drive, n_bootstrap=0)
    assert r.zeta == pytest.approx(0.005, rel=0.05)


def test_a_decay_logged_with_negative_zeros_is_analysed():
    """Found by fuzzing: "-0.000" beside "0.000" counted as a zero crossing (np.signbit), 0/0
    gave a NaN frequency and a traceback. Reference: the decay's own ζ = 0.02."""
    from smartrotor.signal.damping import ringdown

    fs, f, z = 1000.0, 20.0, 0.02
    t = np.arange(3000) / fs
    y = 2.0 * np.exp(-z * 2 * np.pi * f * t) * np.cos(2 * np.pi * f * t) \
        + np.random.default_rng(0).normal(0, 2e-4, t.size)
    y = np.round(y, 3)
    y[np.abs(y) < 5e-4] = -0.0          # the logger's "-0.000"
    assert np.signbit(y[y == 0]).all()
    r = ringdown(y, fs, n_bootstrap=10)
    assert r.zeta == pytest.approx(z, rel=0.05) and r.frequency_hz == pytest.approx(f, rel=0.01)


def test_a_decay_of_tiny_amplitude_is_analysed():
    """Found by fuzzing: the Coulomb fit's start values were clipped inside its bounds by an
    absolute 1e-12, which crossed them for a decay of amplitude 1e-12 (scipy ValueError)."""
    from smartrotor.signal.damping import ringdown

    fs, f, z = 2000.0, 20.0, 0.02
    t = np.arange(6000) / fs
    y = 1e-12 * np.exp(-z * 2 * np.pi * f * t) * np.cos(2 * np.pi * f * t)
    r = ringdown(y, fs, n_bootstrap=10)
    assert r.zeta == pytest.approx(z, rel=0.02)


def test_a_decay_on_a_drifting_sensor_with_the_drive_mapped_is_analysed():
    """Found by fuzzing: a 0.2 units/s drift dominated the lowest bins after the cut and the
    decay was refused with a negative 'dominant frequency'. Reference: ζ = 0.02 of the signal."""
    from smartrotor.signal.damping import ringdown

    fs, tc, z, f = 2000.0, 0.5, 0.02, 20.0
    t = np.arange(int(fs * 3.0)) / fs
    sig = z * 2 * np.pi * f / np.sqrt(1 - z * z)
    y = np.where(t < tc, 1.0, np.exp(-sig * (t - tc))) * np.cos(2 * np.pi * f * t)
    y = y + 0.2 * t + np.random.default_rng(0).normal(0, 1e-3, t.size)
    drive = np.where(t < tc, np.sin(2 * np.pi * f * t), 0.0)
    r = ringdown(y, fs, drive=drive, n_bootstrap=10)
    assert r.frequency_hz == pytest.approx(f, rel=0.01) and r.zeta == pytest.approx(z, rel=0.1)
