# Thin Snakemake script: predictions.csv of a campaign (smartrotor.pipeline.predictions).
# A campaign whose rotor file is invalid gets a table whose every row names the problem: the
# rotor fails the campaigns that use it, not the run.
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir)))  # noqa: F821 - injected by Snakemake
from _log import log_line  # noqa: E402

from smartrotor.errors import SmartrotorError  # noqa: E402
from smartrotor.fileio import write_csv  # noqa: E402
from smartrotor.pipeline.predictions import (  # noqa: E402
    COLUMNS,
    NUMERICAL_FAILURES,
    predict_campaign,
)

sm = snakemake  # noqa: F821
try:
    n = predict_campaign(sm.params.campaign_dir, sm.input.test_points, sm.output[0],
                         identified=sm.input.identified)
    log_line(sm, f"{n} predictions")
except (SmartrotorError, *NUMERICAL_FAILURES) as exc:  # the campaign fails, not the run
    with open(sm.input.test_points, newline="", encoding="utf8") as handle:
        points = [r for r in csv.DictReader(handle) if (r.get("test") or "response") == "response"]
    rows = [{"run_id": r.get("run_id"), "series": r.get("series"), "status": r.get("status"),
             "error": str(exc)} for r in points]
    write_csv(sm.output[0], COLUMNS, rows)
    log_line(sm, f"failed: {exc}")
