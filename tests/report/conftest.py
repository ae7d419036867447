"""Report fixtures: small campaigns run through the real pipeline, and their pages.

``rig-small``: a Froude hover-stand campaign from the virtual rig (three drive frequencies at
900 rpm, a bench ring-down, one record whose file is missing) through ingest, predictions,
identified ζ (and a μ row without an interval) and model curves.

``hostile``: a campaign whose every user-controlled text holds markup — folder name (the
campaign's identity) and campaign.yaml's ``name`` (ignored, with a warning), description,
generator, series, notes, a file name, a mapped channel name (its quality-flag message), a
failed record's error, a rotor file with markup in its name, description and notes, and the
identified parameters' method.  The markup includes template syntax, mathtext (``$\\frac$``
breaks matplotlib), ``</svg>`` and a right-to-left override.
"""

import csv
import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from smartrotor.config import resolve_rotor_path
from smartrotor.fileio import read_csv, write_csv
from smartrotor.pipeline.curves import write_model_curves
from smartrotor.pipeline.identify import identify_zeta
from smartrotor.pipeline.ingest import aggregate_campaign, process_run
from smartrotor.pipeline.predictions import predict_campaign
from smartrotor.records.campaign import list_runs
from smartrotor.records.writers import write_csv as write_record_csv
from smartrotor.report.campaign import write_campaign_page
from smartrotor.report.index import campaign_summary, write_index
from smartrotor.rig.campaign import make_rig_campaign

#: markup that must never reach a page unescaped
MARKUP = ['<script>alert(1)</script>', '"><img src=x onerror=alert(1)>', "&amp;raw&", "'q'",
          "{{ 7*7 }}", r"$\frac$", "javascript:alert(1)", "</svg>", "\u202eRTL"]
XSS = "".join(MARKUP)
#: the hostile folder name (no '/' or '#'; '<', '>', quotes and '&' are legal on Linux)
HOSTILE_FOLDER = "camp<b>\"&'x"


def _pipeline(raw: Path, proc: Path, identified, n_points=6):
    for rid, row in list_runs(raw).items():
        process_run(raw, rid, proc / "records" / f"{rid}.h5", proc / "records" / f"{rid}.json",
                    row=row)
    aggregate_campaign(raw, proc / "records", proc / "test_points.csv", proc / "ringdowns.csv")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        predict_campaign(raw, proc / "test_points.csv", proc / "predictions.csv")
        rows = identified(proc)
        write_csv(proc / "identified.csv", ["campaign", "parameter", "value", "ci_low",
                                            "ci_high", "method", "n"], rows)
        write_model_curves(raw, proc / "test_points.csv", rows, proc / "model_curves.csv",
                           n_points=n_points)
    return rows


def _rig_small(root: Path) -> list[dict]:
    raw, proc = root / "raw" / "rig-small", root / "processed" / "rig-small"
    responses = [dict(run_id=f"f{n}", file=f"records/f{n}.{ext}", series="freq-900rpm", rpm=900,
                      excitation_hz=15.0 * n, voltage_rms=95, notes=f"point {n} of 3")
                 for n, ext in ((1, "tdms"), (2, "lvm"), (3, "csv"))]
    ringdowns = [dict(run_id="rd1", file="records/rd1.csv", series="bench", voltage_rms=30,
                      t_cut=0.2)]
    make_rig_campaign(raw, "froude", responses, ringdowns, seed=5)
    with open(raw / "runsheet.csv", "a", encoding="utf8") as handle:
        handle.write("gone,records/gone.csv,response,freq-900rpm,900,60,95,1,0,false,"
                     "file never written\n")

    def identified(proc):
        z, _ = identify_zeta(read_csv(proc / "ringdowns.csv"), "rig-small")
        return [z, {"campaign": "rig-small", "parameter": "mu_no_bearing", "value": 0.05,
                    "ci_low": 0.0, "ci_high": None, "n": 3,
                    "method": "least squares; the flap amplitude does not change with μ here: "
                              "no interval; lower end clipped at 0"}]

    return _pipeline(raw, proc, identified)


def _hostile(root: Path) -> list[dict]:
    raw = root / "raw" / HOSTILE_FOLDER
    proc = root / "processed" / HOSTILE_FOLDER
    responses = [dict(run_id="p1", file="records/p1.csv", series="s", rpm=900, excitation_hz=15.0,
                      voltage_rms=95)]
    ringdowns = [dict(run_id="rd", file="records/rd.csv", series="b", voltage_rms=30, t_cut=0.2)]
    make_rig_campaign(raw, "froude", responses, ringdowns, seed=6)
    # a record file with markup in its name and an extra channel named with markup
    bad_name = "records/x<b>&'\".csv"
    t = np.arange(2000) / 1000.0
    write_record_csv(raw / bad_name, {"Hall": 2.6 + 0.1 * np.sin(2 * np.pi * 15 * t),
                                      "OncePerRev": np.zeros_like(t),
                                      "<img src=x onerror=alert(1)>": t}, 1000.0,
                     {"Hall": "V", "OncePerRev": "V"})
    rotor = (resolve_rotor_path("froude")).read_text(encoding="utf8")
    rotor = rotor.replace("name: froude", f"name: '{XSS.replace(chr(39), chr(39) * 2)}'")
    rotor = rotor.replace("description: >", f"description: >\n  {XSS}", 1)
    rotor = rotor.replace('note: "two-bladed rotor, sec. IV.A"',
                          'note: "<script>alert(2)</script>&amp;"')
    (raw / "rotor.yaml").write_text(rotor, encoding="utf8")
    text = (raw / "campaign.yaml").read_text(encoding="utf8")
    text = re.sub(r"^name: .*$", lambda _: f"name: '{XSS.replace(chr(39), chr(39) * 2)}'", text,
                  flags=re.M)
    text = re.sub(r"^generator: .*$", 'generator: "<script>alert(3)</script>"', text, flags=re.M)
    text = text.replace("description: >-\n", f"description: >-\n  {XSS}\n")
    text = re.sub(r"^rotor: .*$", "rotor: rotor.yaml", text, flags=re.M)
    # a mapped channel named with markup (only the markup file has it: a missing_channel flag
    # names it on the other records)
    text = text.replace("channels:\n", 'channels:\n  "<img src=x onerror=alert(1)>": torque\n', 1)
    (raw / "campaign.yaml").write_text(text, encoding="utf8")
    with open(raw / "runsheet.csv", newline="", encoding="utf8") as handle:
        rows = list(csv.DictReader(handle))
    for r in rows:
        r["series"] = r["series"] + XSS
        r["notes"] = XSS
    rows.append({**rows[0], "run_id": "markup-file", "file": bad_name})
    rows.append({**rows[0], "run_id": "missing", "file": "records/<script>gone</script>.csv"})
    rows.append({**rows[0], "run_id": "<script>alert(4)</script>"})     # invalid run id
    with open(raw / "runsheet.csv", "w", newline="", encoding="utf8") as handle:
        w = csv.DictWriter(handle, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)

    def identified(proc):
        z, _ = identify_zeta(read_csv(proc / "ringdowns.csv"), HOSTILE_FOLDER)
        z["method"] += XSS
        return [z, {"campaign": HOSTILE_FOLDER, "parameter": "", "value": None, "ci_low": None,
                    "ci_high": None, "method": f"failed: {XSS}", "n": 0}]

    return _pipeline(raw, proc, identified, n_points=3)


def write_pages(root: Path, identified: list[dict]) -> list[Path]:
    """Pages of every campaign under root/processed (and the index) into root/reports."""
    reports = root / "reports"
    campaigns = []
    pages = []
    for proc in sorted((root / "processed").iterdir()):
        raw = root / "raw" / proc.name
        page = reports / f"{proc.name}.html"
        write_campaign_page(proc, page, identified, campaign_dir=raw)
        pages.append(page)
        campaigns.append({**campaign_summary(proc, raw), "href": f"{proc.name}.html"})
    from smartrotor.config import load_rotor

    rotors = [load_rotor("froude"), load_rotor(root / "raw" / HOSTILE_FOLDER / "rotor.yaml")]
    write_index(reports / "index.html", rotors, campaigns, identified)
    return [reports / "index.html", *pages]


@pytest.fixture(scope="session")
def built_report(tmp_path_factory):
    """``(root, pages, identified rows)`` of the two campaigns and the index."""
    root = tmp_path_factory.mktemp("report")
    identified = _rig_small(root) + _hostile(root)
    pages = write_pages(root, identified)
    yield root, pages, identified
    shutil.rmtree(root, ignore_errors=True)


@pytest.fixture(scope="session")
def hostile():
    """``(MARKUP, XSS, HOSTILE_FOLDER)``: the strings the hostile campaign carries."""
    return MARKUP, XSS, HOSTILE_FOLDER
