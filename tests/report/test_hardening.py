"""Hand-made campaign folders shaped to break the page: text the figures or links could misread.

References: the literal input.  A series name, run id or note is shown as the user typed it — in
the figures (SVG text) and in the page — and every link the page makes resolves to the file it
names.
"""

import csv
import html
import re
from html.parser import HTMLParser
from urllib.parse import unquote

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


def test_the_status_and_reason_of_identified_csv_reach_the_page(tmp_path):
    # identified.csv's status column (docs/identification.md): a parameter that is not "ok" is
    # not shown as identified, and why is shown; a failed identification is an error in the index
    from smartrotor.report.html import identified_view
    from smartrotor.report.index import write_index

    insensitive = {"campaign": "demo", "parameter": "mu_bearing", "value": "", "ci_low": "",
                   "ci_high": "", "method": "forced_response_profile", "n": "0",
                   "status": "not_identifiable", "reason": "all 1 usable point(s) insensitive"}
    at_bound = {"campaign": "demo", "parameter": "mu_no_bearing", "value": "0.5",
                "ci_low": "0.49", "ci_high": "0.51", "method": "forced_response_profile",
                "n": "4", "status": "at_bound", "reason": "the best fit is at the search bound"}
    failed = {"campaign": "demo", "parameter": "zeta", "value": "nan", "ci_low": "nan",
              "ci_high": "nan", "method": "bench_ringdown_moving_block", "n": "0",
              "status": "failed", "reason": "rotor <b>file</b> unreadable"}
    assert identified_view(insensitive)["status"] == "not identifiable"
    assert identified_view(at_bound)["status"] == "at bound"
    assert identified_view(failed)["status"] == "failed"
    processed = _campaign(tmp_path)
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page, [insensitive, at_bound, failed])
    text = page.read_text(encoding="utf8")
    assert "not identifiable" in text and "all 1 usable point(s) insensitive" in text
    assert ">at bound<" in text and "the best fit is at the search bound" in text
    assert "rotor &lt;b&gt;file&lt;/b&gt; unreadable" in text
    index = write_index(tmp_path / "reports" / "index.html", [],
                        [{"name": "demo", "href": "demo.html", "summary": ""}],
                        [insensitive, at_bound, failed]).read_text(encoding="utf8")
    assert ("error: zeta (bench_ringdown_moving_block): rotor &lt;b&gt;file&lt;/b&gt; "
            "unreadable") in index
    assert "the best fit is at the search bound" in index


def test_a_one_point_series_is_drawn_around_its_point_with_the_model(monkeypatch):
    # one response record: no sweep to draw a curve along; the axis was ±0.01 Hz around the
    # point and the residuals sat at its edge (offset by 0.006 Hz), the model nowhere
    from smartrotor.report import figures as fg

    figs = []
    monkeypatch.setattr(fg, "to_svg", lambda fig: figs.append(fig) or b"")
    point = {"x": 45.0, "run_id": "one", "flap_amplitude_deg": 4.85,
             "flap_amplitude_std_deg": 0.002,
             "model": {"configured": {"flap_amplitude_deg": 4.80},
                       "identified": {"flap_amplitude_deg": 4.83}}}
    fg.series_figure(fg.SeriesPlot(title="one", swept="excitation_hz", rpm_fixed=900.0,
                                   points=[point], quantities=[fg.QUANTITIES[0]]))
    ax, axr = [a for a in figs[0].axes if a.get_label() != "secondary_xaxis"][:2]
    lo, hi = ax.get_xlim()
    assert lo < 45.0 - 0.5 and hi > 45.0 + 0.5
    # every residual marker within 2 % of the axis width of its point
    xs = [x for c in axr.containers for x in np.atleast_1d(c.lines[0].get_xdata())]
    assert xs and all(abs(x - 45.0) < 0.02 * (hi - lo) for x in xs)
    # the model at the point, both parameter sets, in the upper panel
    models = sorted(float(v) for line in ax.lines if "at the point" in line.get_label()
                    for v in line.get_ydata())
    assert models == pytest.approx([4.80, 4.83])


class _Bidi(HTMLParser):
    """Each text run and attribute value of a page, and whether its bidi controls are closed."""

    OPEN = {"\u202a": "e", "\u202b": "e", "\u202d": "e", "\u202e": "e",
            "\u2066": "i", "\u2067": "i", "\u2068": "i"}

    def __init__(self, text):
        super().__init__(convert_charrefs=True)
        self.open_runs = []
        self.feed(text)

    def _check(self, data):
        stack = []
        for ch in data:
            if ch in self.OPEN:
                stack.append(self.OPEN[ch])
            elif ch == "\u2069" and "i" in stack:      # PDI: closes up to its isolate
                while stack.pop() != "i":
                    pass
            elif ch == "\u202c" and stack and stack[-1] == "e":
                stack.pop()
        if stack:
            self.open_runs.append(data)

    def handle_starttag(self, tag, attrs):
        for _, v in attrs:
            self._check(v or "")

    def handle_data(self, data):
        self._check(data)


def test_a_right_to_left_override_in_a_field_does_not_reverse_the_page(tmp_path):
    # U+202E in a series name reversed the page's own text after it ("(3 points, against ...")
    rlo = "s\u202eeires\u2067x"
    processed = _campaign(tmp_path, series=rlo, run_ids=("r\u202e0", "r1", "r2"))
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    text = page.read_text(encoding="utf8")
    assert rlo in text                                   # shown as typed
    assert _Bidi(text).open_runs == []



def test_a_campaign_of_ring_downs_only_does_not_miss_model_curves(tmp_path):
    # no response record: there are no curves to miss; the page said model_curves.csv was
    # missing and showed an empty point table
    processed = tmp_path / "processed" / "demo"
    _write(processed / "ringdowns.csv", [{"run_id": "rd1", "series": "bench", "test": "ringdown",
                                          "status": "failed", "error": "no free decay"}])
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    text = page.read_text(encoding="utf8")
    assert "model_curves.csv</code> for this campaign" not in text
    assert "No response test point in this campaign." in text
    assert "flap amplitude." in text and "amplitude ." not in text


def test_ring_down_quality_flags_are_in_the_ring_down_table(tmp_path):
    # an analysed ring-down with a non-fatal quality flag: only failed ring-downs showed flags
    processed = tmp_path / "processed" / "demo"
    _write(processed / "ringdowns.csv", [{"run_id": "rd1", "series": "bench", "test": "ringdown",
                                          "status": "ok", "zeta_moving_block": "0.2",
                                          "quality_flags": "clipping", "error": "",
                                          "exclusion_reason": "spread <b>too</b> large"}])
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    table = page.read_text(encoding="utf8").split('id="ringdowns"')[1].split("</table>")[0]
    assert '<span class="flag">clipping</span>' in table
    assert "spread &lt;b&gt;too&lt;/b&gt; large" in table


def test_links_to_the_outputs_survive_a_folder_name_with_url_characters(tmp_path):
    # a processed folder under "out #1 %?": the links were written as paths, so '#' started a
    # fragment and '%' an escape — links to files that do not exist
    from urllib.parse import urlsplit

    processed = _campaign(tmp_path / "out #1 %?")
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    hrefs = re.findall(r'href="([^"#][^"]*)"', page.read_text(encoding="utf8"))
    files = [h for h in hrefs if h.endswith(".csv")]
    assert files
    for href in files:
        url = urlsplit(html.unescape(href))
        assert not url.fragment and not url.query, href
        assert (page.parent / unquote(url.path)).is_file(), href


def test_control_characters_in_a_series_name_leave_the_figure_readable(tmp_path):
    # "\x1b" or "\x0c" from a run-sheet cell went into the SVG text as it is: not well-formed
    # XML, so the browser showed a broken image
    from xml.dom import minidom

    series = "esc\x1b ff\x0c nul\x00 end"
    processed = _campaign(tmp_path, series=series)
    write_campaign_page(processed, tmp_path / "reports" / "demo.html")
    svg = (tmp_path / "reports" / "figures" / "demo" / "series-1.svg").read_bytes()
    minidom.parseString(svg)                           # well-formed
    assert "esc\ufffd ff\ufffd nul\ufffd end" in _svg_text(svg)
