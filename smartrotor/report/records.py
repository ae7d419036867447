"""What the report shows of single records, recomputed from the calibrated HDF5 files.

- :func:`ringdown_plot` — a ring-down's time history with the detected drive cut and free-decay
  window, the moving-block ln-magnitude with the fitted line and its window, and the
  viscous + Coulomb envelope fit where :func:`smartrotor.signal.damping.ringdown` made one.
- :func:`spectrum` — the flap amplitude spectrum of any record with its n/rev and
  drive-frequency markers.

The analysis is that of the ingest step (:func:`smartrotor.signal.damping.ringdown` on the
calibrated flap channel), repeated here for the intermediate quantities the summary tables do not
keep; the bootstrap is skipped (its result is in ``ringdowns.csv``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor.errors import InputError
from smartrotor.records.store import read_record_h5
from smartrotor.report.figures import RingdownPlot
from smartrotor.signal import damping


def _channels(path: str | Path) -> tuple[dict[str, tuple[np.ndarray, str]], dict[str, Any]]:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: calibrated record not found")
    try:
        channels, attrs = read_record_h5(path)
    except OSError as exc:
        raise InputError(f"{path}: not a readable HDF5 record ({exc})") from exc
    if attrs.get("status") != "ok" or "flap" not in channels:
        raise InputError(f"{path}: record failed in the ingest step, no calibrated flap")
    return channels, attrs


def _flap_deg(channels: Mapping[str, tuple[np.ndarray, str]]) -> np.ndarray:
    data, unit = channels["flap"]
    return np.degrees(data) if unit in ("rad", "radian") else np.asarray(data, dtype=float)


def _drive(channels: Mapping[str, tuple[np.ndarray, str]]) -> np.ndarray | None:
    for name in ("drive", "drive_s1"):
        if name in channels:
            return np.asarray(channels[name][0], dtype=float)
    return None


def _block_logmag(x: np.ndarray, omega_dt: float, nb: int) -> np.ndarray:
    """Return ln |Σ_{k=j}^{j+nb−1} x_k e^{−iωkΔt}| for every block start j (moving block)."""
    phasor = np.exp(-1j * omega_dt * np.arange(x.size))
    csum = np.concatenate([[0.0], np.cumsum(x * phasor)])
    return np.log(np.maximum(np.abs(csum[nb:] - csum[:-nb]), 1e-300))


def ringdown_plot(h5_path: str | Path, title: str) -> tuple[RingdownPlot, damping.RingdownResult]:
    """Recompute a ring-down's analysis and the curves of its figure.

    Parameters
    ----------
    h5_path : path
        The record's calibrated HDF5 file (``data/processed/<c>/records/<run>.h5``).
    title : str
        Figure title (plain text).

    Raises
    ------
    InputError
        If the record is missing, failed, or holds no usable free decay.
    """
    channels, attrs = _channels(h5_path)
    fs = float(attrs["sample_rate_hz"])
    y = _flap_deg(channels)
    drive = _drive(channels)
    res = damping.ringdown(y, fs, drive=drive, n_bootstrap=0)
    win, mb = res.window, res.moving_block
    t = np.arange(y.size) / fs
    cut = win.start
    if drive is not None:      # the detected cut, as free_decay_window finds it
        d = np.abs(drive - np.median(drive))
        on = np.flatnonzero(d > 0.2 * d.max()) if d.max() > 0 else np.empty(0, int)
        cut = int(on[-1]) + 1 if on.size else win.start
    seg = y[win.start:win.stop] - win.offset
    nb = max(2, int(round(mb.block_length_s * fs)))
    logm = _block_logmag(seg, 2 * math.pi * mb.frequency_hz / fs, nb)
    block_t = win.start / fs + np.arange(logm.size) / fs
    inside = (block_t >= mb.fit_start_s - 1e-12) & (block_t <= mb.fit_end_s + 1e-12)
    slope = -mb.sigma
    intercept = float(np.mean(logm[inside] - slope * block_t[inside])) if inside.any() else 0.0
    plot = RingdownPlot(
        title=title, t=t, flap_deg=y, cut_s=cut / fs,
        window_s=(win.start / fs, win.stop / fs), block_t=block_t, block_logmag=logm,
        fit_window_s=(mb.fit_start_s, mb.fit_end_s), fit_line=(intercept, slope),
        noise_logmag=float(np.log(damping.SNR_END * win.noise * math.sqrt(nb))), zeta=mb.zeta)
    if res.coulomb is not None:
        (plot.peaks_t, plot.peaks_amp, plot.envelope_t, plot.envelope_amp,
         plot.coulomb_text) = coulomb_curves(y, fs, res)
    else:
        plot.coulomb_text = next((w for w in res.warnings if w.startswith("coulomb")),
                                 "no Coulomb-envelope fit")
    return plot, res


def coulomb_curves(y: np.ndarray, fs: float, res: damping.RingdownResult
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, str]:
    """Half-cycle peaks and the fitted viscous + Coulomb envelope of a ring-down, as fitted.

    The peaks are those the fit was made on — of the free decay and a period after it about the
    window's offset, every turning point above 3× the noise, for the waveform fit
    (:func:`smartrotor.signal.damping.coulomb_waveform_fit`, whose turning points lie on the
    envelope from the first one); of the free decay above 10× the noise without the first, for
    the peak fit (:func:`~smartrotor.signal.damping.coulomb_envelope_fit`) — and their amplitudes
    are taken about the fitted equilibrium.  The envelope
    ``A(t) = (A₀ + b/s) e^{−s(t − t₀)} − b/s`` starts at the first of them and ends with the
    motion (the last turning point of the fit's half cycles, or the last peak).

    Parameters
    ----------
    y : numpy.ndarray
        The record's flap channel [deg].
    fs : float
        Sample rate [Hz].
    res : smartrotor.signal.damping.RingdownResult
        The ring-down analysis of ``y`` (with a Coulomb fit).

    Returns
    -------
    peaks_t, peaks_amp, envelope_t, envelope_amp : numpy.ndarray
        Times from the record's first sample [s] and amplitudes [deg].
    text : str
        ζ, the friction amplitude and how many peaks (half cycles) the fit used.
    """
    win, cf = res.window, res.coulomb
    if cf is None:
        raise InputError("no Coulomb fit to draw")
    half = 0.5 / cf.frequency_hz                       # π/ω_d [s]
    if cf.method == "waveform":
        period = max(2, int(round(fs / res.frequency_hz)))
        tail = np.asarray(y[win.start:min(win.stop + period, len(y))], dtype=float) - win.offset
        pt, pv = damping.half_cycle_peaks(tail, fs, 0.0, 3.0 * win.noise)
        count = f"{cf.n_peaks} half cycles"
        end = max(cf.n_peaks - 1, 0) * half          # to the last turning point of the motion
    else:
        seg = np.asarray(y[win.start:win.stop], dtype=float) - win.offset
        pt, pv = damping.half_cycle_peaks(seg, fs, 0.0, 10.0 * win.noise)
        pt, pv = pt[1:], pv[1:]
        count = f"{cf.n_peaks} peaks"
        end = pt[-1] - pt[0] if pt.size else 0.0
    s = cf.zeta * 2 * math.pi * cf.frequency_hz / math.sqrt(max(1 - cf.zeta**2, 1e-12))
    b = cf.friction_rate
    tt = np.linspace(0.0, max(end, pt[-1] - pt[0] if pt.size else 0.0), 200)
    env = ((cf.amplitude0 + b / s) * np.exp(-s * tt) - b / s if s > 0
           else cf.amplitude0 - b * tt)
    amp = np.abs(pv - cf.offset)
    keep = env > (0.2 * float(amp.min()) if amp.size else 0.0)   # not the plunge to 0 at the stop
    t0 = win.start / fs + (pt[0] if pt.size else 0.0)
    text = (f"ζ = {cf.zeta:.4g}, friction F_c/k = {cf.friction_amplitude:.3g} deg "
            f"({count})")
    return win.start / fs + pt, amp, t0 + tt[keep], env[keep], text


def spectrum(h5_path: str | Path) -> tuple[np.ndarray, np.ndarray, float]:
    """Flap amplitude spectrum of a record: frequencies [Hz], amplitude [deg], sample rate [Hz].

    Hann window, scaled so a sinusoid on a bin shows its amplitude.

    Parameters
    ----------
    h5_path : path
        The record's calibrated HDF5 file.

    Raises
    ------
    InputError
        If the record is missing or failed.
    """
    channels, attrs = _channels(h5_path)
    fs = float(attrs["sample_rate_hz"])
    y = _flap_deg(channels)
    y = y[np.isfinite(y)]
    w = np.hanning(y.size)
    amp = 2.0 * np.abs(np.fft.rfft((y - y.mean()) * w)) / w.sum()
    return np.fft.rfftfreq(y.size, 1.0 / fs), amp, fs


def markers(rpm: float | None, drive_hz: float | None, n_rev: int = 10,
            drive_label: str = "drive") -> list[dict[str, Any]]:
    """Spectrum markers: n/rev lines (n = 1…``n_rev``) at ``rpm`` > 0 and the drive frequency.

    Parameters
    ----------
    rpm : float or None
        Rotor speed [rpm] (no n/rev lines at 0 or None).
    drive_hz : float or None
        Drive frequency [Hz].
    n_rev : int
        Highest harmonic marked.
    drive_label : str
        Label of the drive line.
    """
    out: list[dict[str, Any]] = []
    harmonic = None
    if rpm and rpm > 0 and drive_hz and drive_hz > 0:
        n = round(drive_hz / (rpm / 60.0))
        if 1 <= n <= n_rev and abs(drive_hz - n * rpm / 60.0) < 0.01 * rpm / 60.0:
            harmonic = n          # one line, one label (they overprinted)
    if rpm and rpm > 0:
        out += [{"hz": n * rpm / 60.0, "label": f"{n}P", "kind": "nrev"}
                for n in range(1, n_rev + 1) if n != harmonic]
    if drive_hz and drive_hz > 0:
        out.append({"hz": drive_hz, "label": f"{drive_label} {drive_hz:.4g} Hz"
                    + (f" ({harmonic}P)" if harmonic else ""), "kind": "drive"})
    return out


__all__ = ["coulomb_curves", "markers", "ringdown_plot", "spectrum"]
