"""Tests of the ac-bias drive and the depoling guard (paper sec. V.C).

References: numerical Fourier analysis (FFT) of the sampled waveforms; the paper's depoling limit
(140 V against the polarization on a 7.5-mil PZT-5H sheet, sec. V.C); the statement that the
modified waveforms introduce no flap offset (sec. V.C).
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
import pytest

from smartrotor.config import load_rotor
from smartrotor.errors import InputError
from smartrotor.physics.structure import bender as bm
from smartrotor.physics.structure import drive

MIL = 2.54e-5


@pytest.mark.parametrize("n", [1.0, 2.0, 3.0, 4.5])
def test_harmonics_match_fft_of_waveforms(n):
    samples = 4096
    t = np.arange(samples) / samples
    s1, s2 = drive.ac_bias_signals(t, 95.0, n, 1.0)
    c = drive.ac_bias_harmonics(95.0, n, 10)
    for j, s in enumerate((s1, s2)):
        spec = np.fft.rfft(s) / samples
        ref = np.concatenate([[spec[0].real], 2 * spec[1:11]])
        np.testing.assert_allclose(c[j], ref, atol=1e-6 * 95)


def test_pure_sine_and_sum_of_signals():
    t = np.linspace(0, 1, 2001)
    s1, s2 = drive.ac_bias_signals(t, 95.0, 1.0, 1.0)
    np.testing.assert_array_equal(s1, s2)
    assert np.sqrt(np.mean(s1[:-1] ** 2)) == pytest.approx(95.0, rel=1e-9)
    a1, a2 = drive.ac_bias_signals(t, 95.0, 3.0, 1.0)
    np.testing.assert_allclose(a1 + a2, 4.0 * s1, atol=1e-9)  # (N + 1) S: no offset
    assert drive.ac_bias_gain(3.0) == 2.0


def test_peak_field_against_polarization_from_waveforms():
    t = np.linspace(0, 1, 40001)
    thick = 7.5 * MIL
    for n in (1.0, 3.0):
        s1, s2 = drive.ac_bias_signals(t, 95.0, n, 1.0)
        # top sheet (S1) is against its polarization for S1 < 0, bottom (S2) for S2 > 0
        got = drive.peak_field_against_polarization(95.0, n, [thick, thick, thick],
                                                    [1, -1, -1], [0, 1, 0])
        ref = np.array([max(-s1.min(), 0), max(s2.max(), 0), max(s1.max(), 0)]) / thick
        np.testing.assert_allclose(got, ref, rtol=1e-6)


def test_paper_depoling_limit_refused_and_accepted():
    """140 V against the polarization on 7.5 mil: 95 V rms (134 V peak) passes, 100 V rms fails."""
    mach = load_rotor("mach")
    assert mach.materials["pzt5h"].depoling_field * 7.5 * MIL == pytest.approx(140.0, rel=1e-4)
    fields = bm.depoling_check(mach, 95.0, 3.0)
    assert fields.max() * 7.5 * MIL == pytest.approx(95 * math.sqrt(2))
    with pytest.raises(InputError, match="depoling"):
        bm.depoling_check(mach, 100.0, 3.0)
    with pytest.raises(InputError, match="depoling"):
        bm.static_performance(mach, 100.0, 1.0)
    with pytest.raises(InputError, match="depoling"):
        bm.bench_flap_amplitude(mach, 10.0, 120.0, 3.0)
    # a top sheet on S2 would see N A against its polarization: refused at N = 3
    with pytest.raises(InputError, match="depoling"):
        drive.check_depoling(95.0, 3.0, [7.5 * MIL], [1], [1], [140 / (7.5 * MIL)])



@pytest.mark.parametrize("v_rms", [300.0, 1e306])
def test_depoling_message_names_the_largest_voltage_even_when_the_field_overflows(v_rms):
    """The voltage advised is the limit over the field of 1 V rms (the field is linear in it):
    140 V / (sqrt(2) x 1 V per 7.5 mil) = 98.99 V rms for a pure sine, at any drive; a drive
    whose field overflows (1e306 V rms) advised "at most nan V rms" before."""
    limit = [140 / (7.5 * MIL)]
    with pytest.warns(RuntimeWarning) if v_rms > 1e300 else contextlib.nullcontext():
        with pytest.raises(InputError, match=r"at most 98\.99 V rms"):
            drive.check_depoling(v_rms, 1.0, [7.5 * MIL], [1], [-1], limit)

def test_bad_drive_arguments():
    with pytest.raises(InputError):
        drive.ac_bias_signals([0.0], -1.0)
    with pytest.raises(InputError):
        drive.ac_bias_harmonics(95.0, 0.5)
    with pytest.raises(InputError):
        drive.ac_bias_harmonics(95.0, 3.0, 0)


def test_v13_ac_bias_against_pure_sine_report():
    """V13 (validation, not tuned): 3:1 ac bias vs pure sine of the same 95 V rms.

    The linear drive model gives exactly (N + 1)/2 = 2 in free stroke and block force on the
    symmetric Mach bender; the paper reports about 2x.  The bench amplitude ratio is also 2.
    """
    mach = load_rotor("mach")
    p1 = bm.static_performance(mach, 95.0, 1.0)
    p3 = bm.static_performance(mach, 95.0, 3.0)
    assert p3.free_tip_deflection / p1.free_tip_deflection == pytest.approx(2.0, rel=1e-6)
    assert p3.block_force / p1.block_force == pytest.approx(2.0, rel=1e-6)
    r = (bm.bench_flap_amplitude(mach, 10.0, 95.0, 3.0)
         / bm.bench_flap_amplitude(mach, 10.0, 95.0, 1.0))
    assert r == pytest.approx(2.0, rel=1e-6)
