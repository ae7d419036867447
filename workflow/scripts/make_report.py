# Thin Snakemake script: reports/index.html and data/processed/identified_parameters.csv.
# Lists every campaign (a failed one with every problem), gathers the campaigns' identified.csv,
# and removes the pages and figures of campaigns that are no longer in data/raw/.  The rotors
# are loaded by the names of input.rotors (data/processed/_rotors/<name>.json), so the index
# shows each parameter in SI and in the rotor file's own unit.
import json
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir)))  # noqa: F821 - injected by Snakemake
from _log import log_line  # noqa: E402

from smartrotor.config import load_rotor  # noqa: E402
from smartrotor.pipeline.campaigns import Layout  # noqa: E402
from smartrotor.pipeline.identify import gather_identified  # noqa: E402
from smartrotor.pipeline.summary import record_outcomes  # noqa: E402
from smartrotor.report.index import campaign_summary, write_index  # noqa: E402

sm = snakemake  # noqa: F821
reports = Path(sm.params.reports)
raw = Path(sm.config["raw_dir"])
layout = Layout(raw, sm.params.processed, reports)
rotors = [load_rotor(Path(path).stem) for path in sm.input.rotors]
identified = gather_identified(sm.input.identified, sm.output.identified)
campaigns = []
# the statuses of the campaigns, and of the folders whose name no output path can carry
statuses = [json.loads(Path(path).read_text(encoding="utf-8")) for path in sm.input.status]
statuses += json.loads(sm.params.unnamed)
for status in sorted(statuses, key=lambda s: s["campaign"]):
    name = status["campaign"]
    if status["status"] == "ok":
        entry = {**campaign_summary(Path(sm.params.processed) / name, raw / name),
                 "href": f"{name}.html"}
        # every failed record by name and reason (file, row), as in the console summary
        entry["errors"] = [f"record {run_id or '(no run_id)'} failed: {reason}"
                           for run_id, reason in record_outcomes(layout, name)[1]]
    else:
        problems = [p for p in status["problems"] if p["fatal"]]
        errors = [f"{p['file']}" + (f" line {p['line']}" if p.get("line") else "")
                  + (f" [{p['key']}]" if p.get("key") else "") + f": {p['message']}"
                  for p in problems]
        entry = {"name": name, "href": "", "summary": "failed campaign: nothing processed",
                 "synthetic": bool(status.get("synthetic")), "errors": errors}
    campaigns.append(entry)
write_index(sm.output.index, rotors, campaigns, identified)
keep = set(sm.params.ok)
removed = []
for page in reports.glob("*.html"):
    if page.name != "index.html" and page.stem not in keep:
        page.unlink()
        removed.append(page.name)
figures = reports / "figures"
if figures.is_dir():
    for folder in figures.iterdir():
        if folder.is_dir() and folder.name not in keep:
            shutil.rmtree(folder)
            removed.append(f"figures/{folder.name}")
log_line(sm, f"{len(campaigns)} campaigns ({len(keep)} ok); removed {removed or 'nothing'}")
