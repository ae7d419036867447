"""Figures of the correlation report, drawn with matplotlib (Agg) and returned as SVG bytes.

Nothing here computes physics or reads files: the figures plot what the pipeline wrote
(``model_curves.csv``, ``test_points.csv``) and what :mod:`smartrotor.report.records` recomputed
from the HDF5 records.  SVG text is kept as text (``svg.fonttype = none``) and the files carry no
date, so the same inputs give the same bytes.  Text that comes from the campaign (titles: series
names, run ids) is drawn literally (``parse_math=False``): a ``$`` in a series name is neither
mathtext nor an error; and characters XML cannot hold (control characters) are replaced
(:func:`plain`), so the SVG stays readable.
"""

from __future__ import annotations

import io
import math
import re
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

CONFIGURED = {"color": "#1f4e79", "ls": "-", "label": "model, configured parameters"}
IDENTIFIED = {"color": "#c2185b", "ls": "--", "label": "model, identified parameters"}
TEST = {"color": "#111111", "label": "test (±2σ noise floor)"}

#: measured quantities: key in test_points.csv / model_curves.csv, label, unit, std key, kind
QUANTITIES = (
    ("flap_amplitude_deg", "flap amplitude", "deg", "flap_amplitude_std_deg", "amplitude"),
    ("flap_phase_deg", "flap phase", "deg", "flap_phase_std_deg", "phase"),
    ("thrust_amplitude_N", "rotor thrust amplitude", "N", "thrust_amplitude_std_N", "amplitude"),
    ("thrust_phase_deg", "rotor thrust phase", "deg", "thrust_phase_std_deg", "phase"),
    ("flap_moment_amplitude_Nm", "root flap moment amplitude (one blade)", "N·m",
     "flap_moment_amplitude_std_Nm", "amplitude"),
    ("torque_amplitude_Nm", "rotor torque amplitude", "N·m", "torque_amplitude_std_Nm",
     "amplitude"),
)
X_LABEL = {"rpm": "rotor speed [rpm]", "excitation_hz": "drive frequency [Hz]"}


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"svg.fonttype": "none", "font.size": 9, "axes.titlesize": 9,
                         "axes.labelsize": 9, "legend.fontsize": 8,
                         "font.family": ["DejaVu Sans", "sans-serif"],
                         "svg.hashsalt": "smartrotor"})
    return plt


#: characters XML 1.0 does not allow (C0 controls but tab, newline and return; U+FFFE, U+FFFF;
#: lone surrogates): one of them in an SVG text makes the whole figure unreadable
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff\ud800-\udfff]")


def plain(text: Any) -> str:
    """Return campaign text as a figure may draw it: characters XML cannot hold become U+FFFD.

    Parameters
    ----------
    text : Any
        A title or label from the campaign (series, run id).
    """
    return _NOT_XML.sub("\ufffd", str(text))


def to_svg(fig: Any) -> bytes:
    """SVG bytes of a figure (closed afterwards).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure to render.
    """
    plt = _plt()
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", metadata={"Date": None})
    plt.close(fig)
    return buf.getvalue()


def wrap_deg(x: np.ndarray | float) -> np.ndarray:
    """Wrap angles to [−180°, 180°) [deg].

    Parameters
    ----------
    x : ndarray or float
        Angles [deg].
    """
    return (np.asarray(x, dtype=float) + 180.0) % 360.0 - 180.0


@dataclass
class SeriesPlot:
    """What one series figure shows.

    Attributes
    ----------
    title : str
    swept : {"rpm", "excitation_hz"}
    rpm_fixed : float or None
        Rotor speed of a frequency sweep [rpm] (per-rev axis when > 0).
    curves : dict
        ``"configured"`` / ``"identified"`` → ``{"x": array, key: array}`` along the sweep.
    points : list of dict
        Test points: ``x``, measured keys, std keys, and ``model`` →
        ``{"configured": {key: value}, "identified": {...}}`` at the point's own conditions.
    quantities : list of tuple
        The rows of :data:`QUANTITIES` measured in this series.
    series : str
        The run sheet's series name.
    """

    title: str
    swept: str
    rpm_fixed: float | None
    curves: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    points: list[dict[str, Any]] = field(default_factory=list)
    quantities: list[tuple] = field(default_factory=list)
    series: str = ""


def _residual(kind: str, meas: float, model: float) -> float:
    """Return the error of the model at a point: ``model - test`` [deg] or [% of test].

    The same definition as the test-point table and ``identification_points.csv``.
    """
    if kind == "phase":
        return float(wrap_deg(model - meas))
    if abs(meas) <= 1e-6 * max(abs(model), 1e-300):   # no test value to be relative to
        return float("nan")
    return 100.0 * (model - meas) / meas


def series_figure(plot: SeriesPlot) -> bytes:
    """Model curves and test points, each quantity above its residual panel (SVG).

    Parameters
    ----------
    plot : SeriesPlot
        The series: test points with their uncertainty, the model curves, the swept variable.
    """
    plt = _plt()
    n = max(1, len(plot.quantities))
    ncol = min(n, 3)
    nrow = math.ceil(n / ncol)
    fig = plt.figure(figsize=(4.1 * ncol, 3.9 * nrow), layout="constrained")
    grid = fig.add_gridspec(2 * nrow, ncol, height_ratios=[3, 1.25] * nrow)
    xs = np.array([p["x"] for p in plot.points], dtype=float)
    # one point, or all at the same x: an axis of its own width around it (matplotlib would
    # make one of ±0.01 around the point, and the residuals' side-by-side offset its width)
    span = float(np.ptp(xs)) if xs.size > 1 else 0.0
    lone = span <= 0.0 and xs.size > 0
    if lone:
        span = max(0.1 * abs(float(xs[0])), 1.0)
    for i, (key, label, unit, std_key, kind) in enumerate(plot.quantities):
        r, c = divmod(i, ncol)
        ax = fig.add_subplot(grid[2 * r, c])
        axr = fig.add_subplot(grid[2 * r + 1, c], sharex=ax)
        for name, style in (("configured", CONFIGURED), ("identified", IDENTIFIED)):
            cur = plot.curves.get(name)
            if cur is not None and key in cur and np.isfinite(cur[key]).any():
                y = cur[key]
                if kind == "phase":   # no jumps of 360° drawn as lines
                    y = np.degrees(np.unwrap(np.radians(np.where(np.isfinite(y), y, 0.0))))
                    y = np.where(np.isfinite(cur[key]), y, np.nan)
                ax.plot(cur["x"], y, color=style["color"], ls=style["ls"], lw=1.5,
                        label=style["label"])
            else:   # no curve (one point, no model_curves.csv): the model at each test point
                at = [(p["x"], p["model"].get(name, {}).get(key)) for p in plot.points]
                at = [(x, v) for x, v in at if v is not None and np.isfinite(v)]
                if at:
                    ax.plot([x for x, _ in at], [v for _, v in at], ls="none",
                            marker="_" if name == "configured" else "x", ms=14, mew=2,
                            color=style["color"], label=style["label"] + " (at the point)")
            res, err = [], []
            for p in plot.points:
                model = p["model"].get(name, {}).get(key)
                meas = p.get(key)
                if model is None or meas is None:
                    res.append(np.nan)
                    err.append(np.nan)
                    continue
                res.append(_residual(kind, meas, model))
                s = p.get(std_key)
                if s is None or not np.isfinite(res[-1]):
                    err.append(np.nan)
                else:
                    err.append(2 * s if kind == "phase" else 200.0 * s / abs(meas))
            if np.isfinite(res).any():   # the two models side by side at each point
                dx = 0.006 * span * (-1 if name == "configured" else 1)
                axr.errorbar(xs + dx, res, yerr=np.nan_to_num(np.asarray(err), nan=0.0), fmt="o",
                             ms=4, color=style["color"], mfc="white" if name == "identified"
                             else style["color"], capsize=2, lw=1)
        meas = np.array([p.get(key) if p.get(key) is not None else np.nan for p in plot.points],
                        dtype=float)
        std = np.array([p.get(std_key) if p.get(std_key) is not None else 0.0
                        for p in plot.points], dtype=float)
        if kind == "phase" and plot.curves.get("configured") is not None:
            ref = plot.curves["configured"].get(key)
            if ref is not None and np.isfinite(ref).any():   # put test phases on the curve's branch
                ref_at = np.interp(xs, plot.curves["configured"]["x"],
                                   np.degrees(np.unwrap(np.radians(np.nan_to_num(ref)))))
                meas = ref_at + wrap_deg(meas - ref_at)
        ax.errorbar(xs, meas, yerr=2 * std, fmt="o", ms=4.5, color=TEST["color"], capsize=2.5,
                    lw=1, label=TEST["label"], zorder=5)
        if lone:
            ax.set_xlim(xs[0] - 0.5 * span, xs[0] + 0.5 * span)
        ax.set_ylabel(f"{label} [{unit}]")
        ax.grid(alpha=0.3)
        ax.tick_params(labelbottom=False)
        if not axr.lines and not axr.collections:
            axr.text(0.5, 0.5, "test ≈ 0 here: no relative error", ha="center",
                     va="center", transform=axr.transAxes, fontsize=8, color="#666")
        axr.axhline(0.0, color="#888", lw=0.8)
        axr.set_ylabel("model − test\n[% of test]" if kind == "amplitude"
                       else "model − test\n[deg]")
        axr.set_xlabel(X_LABEL[plot.swept])
        axr.grid(alpha=0.3)
        if plot.swept == "excitation_hz" and plot.rpm_fixed and plot.rpm_fixed > 0:
            rev = plot.rpm_fixed / 60.0
            top = ax.secondary_xaxis("top", functions=(lambda f, rev=rev: f / rev,
                                                       lambda m, rev=rev: m * rev))
            top.set_xlabel(f"per rev at {plot.rpm_fixed:.0f} rpm")
        if i == 0:
            ax.legend(loc="best", framealpha=0.85)
    fig.suptitle(plain(plot.title), fontsize=10, parse_math=False)
    return to_svg(fig)


@dataclass
class RingdownPlot:
    """What one ring-down figure shows (arrays from :mod:`smartrotor.report.records`)."""

    title: str
    t: np.ndarray
    flap_deg: np.ndarray
    cut_s: float
    window_s: tuple[float, float]
    block_t: np.ndarray
    block_logmag: np.ndarray
    fit_window_s: tuple[float, float]
    fit_line: tuple[float, float]          # ln|F| = a + b t over the fit window
    noise_logmag: float
    zeta: float
    peaks_t: np.ndarray | None = None
    peaks_amp: np.ndarray | None = None
    envelope_t: np.ndarray | None = None
    envelope_amp: np.ndarray | None = None
    coulomb_text: str = ""


def ringdown_figure(p: RingdownPlot) -> bytes:
    """Time history with the cut, moving-block ln-magnitude with its fit, Coulomb envelope.

    Parameters
    ----------
    p : RingdownPlot
        The ring-down's time history, cut, moving-block and Coulomb fits.
    """
    plt = _plt()
    # three panels of fixed size: a fixed layout (constrained layout took half the figure's
    # rendering time on the 2-core machine)
    fig, axes = plt.subplots(1, 3, figsize=(12.3, 3.3))
    fig.subplots_adjust(left=0.055, right=0.99, bottom=0.16, top=0.83, wspace=0.27)
    ax = axes[0]
    span = max(p.window_s[1] - p.cut_s, 1e-6)
    lo, hi = max(p.t[0], p.cut_s - 1.5 * span), min(p.t[-1], p.window_s[1] + span)
    # only the samples in view (and one either side): a record of seconds at kHz rates
    # would otherwise put every sample into the SVG
    shown = slice(max(int(np.searchsorted(p.t, lo)) - 1, 0), int(np.searchsorted(p.t, hi)) + 1)
    ax.plot(p.t[shown] * 1e3, p.flap_deg[shown], color="#333", lw=0.8)
    ax.axvspan(p.window_s[0] * 1e3, p.window_s[1] * 1e3, color="#1f4e79", alpha=0.12,
               label="free decay analysed")
    ax.axvline(p.cut_s * 1e3, color="#c62828", lw=1.2, label="drive cut detected")
    ax.set_xlim(lo * 1e3, hi * 1e3)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("flap [deg]")
    ax.legend(loc="upper right", framealpha=0.85)
    ax.set_title("time history (around the cut)")
    ax = axes[1]
    inside = (p.block_t >= p.fit_window_s[0] - 1e-12) & (p.block_t <= p.fit_window_s[1] + 1e-12)
    ax.plot(p.block_t * 1e3, p.block_logmag, color="#bbb", lw=1, label="all blocks")
    ax.plot(p.block_t[inside] * 1e3, p.block_logmag[inside], color="#1f4e79", lw=2,
            label="blocks fitted")
    tl = np.array(p.fit_window_s)
    ax.plot(tl * 1e3, p.fit_line[0] + p.fit_line[1] * tl, color="#c2185b", ls="--", lw=1.5,
            label=f"fit: ζ = {p.zeta:.4g}")
    ax.axhline(p.noise_logmag, color="#888", ls=":", lw=1, label="noise limit")
    ax.set_xlabel("block start [ms]")
    ax.set_ylabel("ln |F| (moving block)")
    ax.legend(loc="upper right", framealpha=0.85)
    ax.set_title("moving block")
    ax = axes[2]
    if p.peaks_t is not None and p.envelope_t is not None and p.peaks_amp is not None:
        ax.plot(p.peaks_t * 1e3, p.peaks_amp, "o", ms=3.5, color="#333", label="half-cycle peaks")
        ax.plot(p.envelope_t * 1e3, p.envelope_amp, color="#c2185b", lw=1.5,
                label="viscous + Coulomb fit")
        ax.set_yscale("log")
        ax.legend(loc="upper right", framealpha=0.85)
        ax.text(0.03, 0.05, textwrap.fill(plain(p.coulomb_text), 44), transform=ax.transAxes,
                fontsize=8, parse_math=False)
    else:
        ax.text(0.5, 0.5, textwrap.fill(plain(p.coulomb_text or "no Coulomb-envelope fit"), 36),
                ha="center", va="center", transform=ax.transAxes, fontsize=8, parse_math=False)
        ax.set_xticks([])
        ax.set_yticks([])
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("peak amplitude [deg]")
    ax.set_title("Coulomb envelope")
    for a in axes:
        a.grid(alpha=0.3)
    fig.suptitle(plain(p.title), fontsize=10, parse_math=False)
    return to_svg(fig)


def spectrum_figure(title: str, freq_hz: np.ndarray, amp_deg: np.ndarray,
                    markers: Sequence[Mapping[str, Any]], f_max: float) -> bytes:
    """Amplitude spectrum of the flap with n/rev and drive-frequency markers (SVG).

    Parameters
    ----------
    title : str
        Figure title (plain text).
    freq_hz : ndarray
        Frequencies [Hz].
    amp_deg : ndarray
        Flap amplitude [deg].
    markers : sequence of mapping
        Vertical markers: ``frequency_hz`` [Hz] and ``label`` (n/rev, drive).
    f_max : float
        Upper end of the frequency axis [Hz].
    """
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.0, 3.0))
    fig.subplots_adjust(left=0.1, right=0.98, bottom=0.16, top=0.8)
    keep = (freq_hz > 0) & (freq_hz <= f_max)
    ymax = float(np.max(amp_deg[keep])) if keep.any() else 1.0
    floor = max(float(np.percentile(amp_deg[keep], 2)) if keep.any() else 0.0, ymax * 1e-6,
                1e-12)
    # log10 on a linear axis with decade ticks: a matplotlib log axis costs 5x the drawing
    ax.plot(freq_hz[keep], np.log10(np.maximum(amp_deg[keep], floor)), color="#333", lw=0.8)
    top = math.log10(ymax)
    for m in markers:
        style = ({"color": "#c62828", "ls": "-", "lw": 1.2} if m["kind"] == "drive"
                 else {"color": "#1f4e79", "ls": ":", "lw": 1.0})
        ax.axvline(m["hz"], **style)
        if m["kind"] == "drive":      # a long label: across, beside its line, inside the axes
            right = m["hz"] > 0.7 * f_max
            ax.text(m["hz"] + (-0.01 if right else 0.01) * f_max, top + 1.1, m["label"],
                    ha="right" if right else "left", va="center", fontsize=7,
                    color=style["color"])
        else:
            ax.text(m["hz"], top + 0.3, m["label"], rotation=90, ha="center", va="bottom",
                    fontsize=7, color=style["color"])
    lo, hi = math.log10(floor) - 0.3, top + 1.6
    ax.set_ylim(lo, hi)
    decades = np.arange(math.ceil(lo), math.floor(hi) + 1)
    ax.set_yticks(decades, [f"1e{int(d)}" if d else "1" for d in decades])
    ax.set_xlim(0, f_max)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("flap amplitude [deg]")
    ax.grid(alpha=0.3)
    ax.set_title(plain(title), parse_math=False)
    return to_svg(fig)


__all__ = ["QUANTITIES", "RingdownPlot", "SeriesPlot", "plain", "ringdown_figure",
           "series_figure", "spectrum_figure", "to_svg", "wrap_deg"]
