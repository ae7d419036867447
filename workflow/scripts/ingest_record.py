# Thin Snakemake script: process one record (smartrotor.pipeline.ingest.process_run).
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir)))  # noqa: F821 - injected by Snakemake
from _log import log_line  # noqa: E402

from smartrotor.pipeline.ingest import process_run  # noqa: E402

sm = snakemake  # noqa: F821
summary = process_run(sm.params.campaign_dir, sm.wildcards.run_id, sm.output.h5,
                      sm.output.summary, row=json.loads(sm.params.row),
                      planned_stamp=sm.params.stamp)
log_line(sm, f"{sm.wildcards.run_id}: {summary['status']} {summary.get('error') or ''}")
