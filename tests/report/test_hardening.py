"""Hand-made campaign folders shaped to break the page: text the figures or links could misread.

References: the literal input.  A series name, run id or note is shown as the user typed it — in
the figures (SVG text) and in the page — and every link the page makes resolves to the file it
names.
"""

import csv
import html
import re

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
