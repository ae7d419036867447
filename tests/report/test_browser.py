"""Every report page in a real browser: headless Chromium from ``file://``.

Skipped when no Chromium is installed (Debian: ``apt-get install chromium`` or
``chromium-headless-shell``; ``$CHROMIUM`` names another binary).  Run with ``make
test-browser``.  Reference: the browser itself — a page fails on a console error or uncaught
exception, a resource that did not load, an image that did not render, a link to a file that
does not exist or to an id the page does not have.  Pages checked: those of the small campaigns
of conftest.py (one of them hostile), every page under ``reports/`` if ``make run`` has written
them (or under ``$SMARTROTOR_REPORTS``), and a campaign page copied alone into an empty folder
(the e-mailed file: its figures must still render).
"""

import importlib.util
import os
import shutil
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

# the driver beside this file (tests are not a package: --import-mode=importlib)
_spec = importlib.util.spec_from_file_location("report_browser",
                                               Path(__file__).with_name("browser.py"))
_driver = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_driver)
Browser, find_chromium, inspect_page = _driver.Browser, _driver.find_chromium, _driver.inspect_page

pytestmark = pytest.mark.skipif(find_chromium() is None, reason="no Chromium installed")
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def browser():
    b = Browser(find_chromium())
    yield b
    b.close()


def _repo_pages():
    folder = Path(os.environ.get("SMARTROTOR_REPORTS", ROOT / "reports"))
    return sorted(folder.glob("*.html")) if folder.is_dir() else []


def _problems(result, path):
    out = [f"console: {c}" for c in result["console"]]
    out += [f"failed load: {f}" for f in result["failed"]]
    if not result["loaded"]:
        out.append("load event never fired")
    out += [f"image not rendered: {i['alt'] or i['src']}" for i in result["images"]
            if not i["ok"]]
    if result.get("width", 0) > result.get("viewport", 0):   # wide tables scroll, text wraps
        out.append(f"page wider than the window: {result['width']} > {result['viewport']} px")
    ids = set(result["ids"])
    for link in result["links"]:
        url = urlparse(link["href"])
        if link["raw"].startswith("#"):
            if link["raw"][1:] not in ids:
                out.append(f"link to a missing id: {link['raw']}")
        elif url.scheme == "file":
            target = Path(unquote(url.path))
            if not target.exists():
                out.append(f"broken link: {link['raw']} -> {target}")
            elif url.fragment and target.resolve() == path.resolve() \
                    and url.fragment not in ids:
                out.append(f"link to a missing id: {link['raw']}")
        else:
            out.append(f"link leaves the report: {link['raw']}")
    return out


def test_generated_pages_load_cleanly(browser, built_report):
    _, built, _ = built_report
    pages = list(built) + _repo_pages()
    problems = {}
    for page in pages:
        result = inspect_page(browser, page)
        assert result["title"], page
        found = _problems(result, page)
        if found:
            problems[page.name] = found
        if page.name == "index.html":
            continue
        if page in built:      # the test campaigns have all three kinds of figure
            assert len(result["images"]) >= 3, page      # series, ring-down, spectra
        else:                  # any campaign: a figure for every analysed record (a spectrum)
            text = page.read_text(encoding="utf8")
            assert result["images"] or "No analysed record." in text, page
    assert problems == {}


def test_campaign_page_is_self_contained(browser, built_report, tmp_path):
    _, pages, _ = built_report
    page = next(p for p in pages if p.name == "rig-small.html")
    alone = tmp_path / "mailed" / page.name
    alone.parent.mkdir()
    shutil.copy(page, alone)
    result = inspect_page(browser, alone)
    assert result["images"] and all(i["ok"] for i in result["images"])
    assert result["console"] == [] and result["failed"] == []


def test_the_check_sees_a_broken_page(browser, tmp_path):
    # the control: a page with each fault must be reported with each of them
    bad = tmp_path / "bad.html"
    bad.write_text('<!DOCTYPE html><title>bad</title><img src="missing.png" alt="gone">'
                   '<a href="nope.csv">x</a><a href="#nowhere">y</a>'
                   '<script>console.error("boom")</script>', encoding="utf8")
    found = "\n".join(_problems(inspect_page(browser, bad), bad))
    for expected in ("console: boom", "image not rendered: gone", "broken link: nope.csv",
                     "link to a missing id: #nowhere", "ERR_FILE_NOT_FOUND"):
        assert expected in found, found


def test_long_unbroken_text_stays_within_the_window(browser, tmp_path):
    # a 400-character word (series, notes, description) widened the page beyond the window
    import csv

    from smartrotor.report.campaign import write_campaign_page

    long = "L" * 400
    processed = tmp_path / "processed" / "demo"
    processed.mkdir(parents=True)
    rows = [{"run_id": f"r{i}", "series": "s" + long, "rpm": 300 * (i + 1), "excitation_hz": 15,
             "flap_amplitude_deg": 8 - i, "flap_phase_deg": -10, "status": "ok",
             "quality_flags": "", "notes": "n" + long} for i in range(3)]
    with open(processed / "test_points.csv", "w", newline="", encoding="utf8") as handle:
        w = csv.DictWriter(handle, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    page = tmp_path / "reports" / "demo.html"
    write_campaign_page(processed, page)
    result = inspect_page(browser, page)
    assert result["width"] <= result["viewport"], (result["width"], result["viewport"])
