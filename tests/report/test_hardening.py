"""Hand-made campaign folders shaped to break the page: text the figures or links could misread.

References: the literal input.  A series name, run id or note is shown as the user typed it — in
the figures (SVG text) and in the page — and every link the page makes resolves to the file it
names.
"""

import csv
import html
import re

import numpy as np
import pytest

from smartrotor.report.campaign import write_campaign_page


def _write(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf8") as handle:
        w = csv.DictWriter(handle, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _campaign(tmp_path, series="rpm-sweep", run_ids=("r0", "r1", "r2")):
    processed = tmp_path / "processed" / "demo"
    tp, pr = [], []
    for i, (rid, rpm) in enumerate(zip(run_ids, (300, 600, 900), strict=False)):
        tp.append({"run_id": rid, "series": series, "rpm": rpm, "excitation_hz": 15,
                   "voltage_rms": 95, "collective_deg": 0, "flap_amplitude_deg": 8 - 2 * i,
                   "flap_phase_deg": -10, "status": "ok", "quality_flags": "", "notes": ""})
        pr.append({"run_id": rid, "flap_amplitude_deg": 8.1 - 2 * i, "flap_phase_deg": -11,
                   "converged": "true", "stable": "true", "error": ""})
    _write(processed / "test_points.csv", tp)
    _write(processed / "predictions.csv", pr)
    return processed


def _svg_text(svg: bytes) -> str:
    return html.unescape(re.sub(r"<[^>]+>", "", svg.decode("utf8")))


def test_dollar_signs_in_a_series_name_are_text_not_mathtext(tmp_path):
    # matplotlib reads $...$ as mathtext: "$\frac$" raised (no page), "$x^2$" was typeset
    series = r"cost $\frac$ and $x^2$ <b>&"
    processed = _campaign(tmp_path, series=series)
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    svg = (tmp_path / "reports" / "figures" / "demo" / "series-1.svg").read_bytes()
    assert series in _svg_text(svg)
    assert html.escape(series, quote=False) in page.read_text(encoding="utf8")


def test_coulomb_panel_draws_the_fit_through_the_peaks_it_was_made_on(tmp_path):
    # a viscous + Coulomb decay after a drive cut (ζ = 0.2, F_c/k = 0.3 deg): the ring-down's
    # fit is the waveform fit (turning points from the first one on the envelope); the panel
    # drew the peak fit's envelope instead, from the second peak at the first one's amplitude
    from smartrotor.records.store import write_record_h5
    from smartrotor.report.records import ringdown_plot
    from smartrotor.signal.damping import coulomb_decay

    fs, wd, cut = 10000.0, 2 * np.pi * 70.0, 0.1
    t = np.arange(int(0.4 * fs)) / fs
    drive = np.where(t < cut, 100 * np.sin(wd * t), 0.0)
    y = np.where(t < cut, 15 * np.cos(wd * t), coulomb_decay(t, cut, 15.0, wd, 0.2, 0.3, 0.0))
    y = y + np.random.default_rng(1).normal(0.0, 0.01, t.size)
    write_record_h5(tmp_path / "rd.h5", {"flap": (y, "deg"), "drive": (drive, "V")},
                    {"status": "ok", "sample_rate_hz": fs})
    plot, res = ringdown_plot(tmp_path / "rd.h5", "rd")
    assert res.coulomb is not None and plot.peaks_t.size >= 3
    # the true turning points: 15 deg at the cut, then |u_{k+1}| = q|u_k| − (1 + q)Δ
    q = np.exp(-np.pi * 0.2 / np.sqrt(1 - 0.04))
    true = [15.0]
    while len(true) < plot.peaks_t.size:
        true.append(q * true[-1] - (1 + q) * 0.3)
    assert plot.peaks_amp == pytest.approx(true, rel=0.02)
    assert plot.envelope_t[0] == pytest.approx(plot.peaks_t[0], abs=1 / fs)
    at_peaks = np.interp(plot.peaks_t, plot.envelope_t, plot.envelope_amp)
    assert at_peaks == pytest.approx(plot.peaks_amp, rel=0.05)
