# Thin Snakemake script: a campaign's identified.csv and identification_points.csv
# (smartrotor.pipeline.identify).  A campaign whose identification cannot run (invalid rotor,
# unreadable tables) gets a failed row with the reason: nothing vanishes silently.
import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir)))  # noqa: F821 - injected by Snakemake
from _log import log_line  # noqa: E402

from smartrotor.errors import SmartrotorError  # noqa: E402
from smartrotor.fileio import write_csv  # noqa: E402
from smartrotor.pipeline.identify import (  # noqa: E402
    COLUMNS,
    POINT_COLUMNS,
    failed_row,
    identify_campaign,
)
from smartrotor.pipeline.predictions import NUMERICAL_FAILURES  # noqa: E402

sm = snakemake  # noqa: F821
out = Path(sm.output.identified).parent
try:
    rows = identify_campaign(sm.params.campaign_dir, sm.params.processed_dir, out_dir=out)
except (SmartrotorError, *NUMERICAL_FAILURES) as exc:  # the campaign fails, not the run
    rows = [failed_row(sm.wildcards.campaign, "", "", exc)]
    write_csv(sm.output.identified, COLUMNS, rows)
    write_csv(sm.output.points, POINT_COLUMNS, [])
log_line(sm, "; ".join(f"{r.get('parameter') or '-'} {r.get('status')} {r.get('value')} "
                       f"{r.get('method')}" for r in rows))
