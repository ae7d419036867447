"""Synthetic records with known truth, written in all three formats (fixtures)."""

import numpy as np
import pytest

from smartrotor.records.writers import write_csv, write_lvm, write_tdms

WRITERS = {"tdms": write_tdms, "lvm": write_lvm, "csv": write_csv}


def _write(tmp_path, fmt, channels, fs, name="rec"):
    path = tmp_path / f"{name}.{fmt}"
    kwargs = {} if fmt == "tdms" else {"decimals": 9}
    WRITERS[fmt](path, channels, fs, {k: "V" for k in channels}, **kwargs)
    return path


@pytest.fixture
def write_record(tmp_path):
    """write_record(fmt, channels, fs, name) -> path."""
    return lambda fmt, channels, fs, name="rec": _write(tmp_path, fmt, channels, fs, name)


def decay(zeta, fn_hz=20.0, fs=2000.0, noise=0.005, pre_s=0.25, post_decays=12.0, seed=0,
          offset=0.0):
    """Forced steady response, cut at ``pre_s``, then an exact viscous free decay.

    Returns t, response (amplitude 1 at the cut, plus offset and white noise of ``noise``),
    drive, damped frequency [Hz].
    """
    wn = 2 * np.pi * fn_hz
    wd = wn * np.sqrt(1 - zeta**2)
    s = zeta * wn
    duration = pre_s + post_decays / s
    t = np.arange(int(duration * fs)) / fs
    tau = t - pre_s
    y = np.where(t < pre_s, np.cos(wd * tau), np.exp(-s * tau) * np.cos(wd * tau))
    drive = np.where(t < pre_s, np.sin(wd * tau), 0.0)
    rng = np.random.default_rng(seed)
    return (t, y + offset + noise * rng.standard_normal(t.size),
            drive + 1e-3 * rng.standard_normal(t.size), wd / (2 * np.pi))
