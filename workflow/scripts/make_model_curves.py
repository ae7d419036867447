# Thin Snakemake script: data/processed/<campaign>/model_curves.csv (smartrotor.pipeline.curves).
# A campaign whose rotor cannot be loaded gets a one-row table naming the problem: the rotor
# fails the campaigns that use it, not the run.
import sys
from pathlib import Path

sys.path.insert(0, str(Path(snakemake.scriptdir)))  # noqa: F821 - injected by Snakemake
from _log import log_line  # noqa: E402

from smartrotor.errors import SmartrotorError  # noqa: E402
from smartrotor.fileio import write_csv  # noqa: E402
from smartrotor.pipeline.curves import COLUMNS, N_POINTS, write_model_curves  # noqa: E402
from smartrotor.pipeline.predictions import NUMERICAL_FAILURES  # noqa: E402

sm = snakemake  # noqa: F821
try:
    n = write_model_curves(sm.params.campaign_dir, sm.input.test_points, sm.input.identified,
                           sm.output[0], n_points=int(sm.params.get("n_points") or N_POINTS))
    log_line(sm, f"{n} model-curve rows")
except (SmartrotorError, *NUMERICAL_FAILURES) as exc:  # the campaign fails, not the run
    write_csv(sm.output[0], COLUMNS, [{"error": str(exc)}])
    log_line(sm, f"failed: {exc}")
