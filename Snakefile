# smartrotor workflow: ingest -> process -> model -> identify -> report.
# Run with `make run` (or `snakemake --cores 2`).  Every rule file in workflow/rules/ is included.
from pathlib import Path

from snakemake.utils import validate

configfile: "config/config.yaml"
validate(config, "workflow/schemas/config.schema.yaml")

RAW = Path(config["raw_dir"])
PROCESSED = Path(config["processed_dir"])
REPORTS = Path(config["reports_dir"])


rule all:
    input:
        REPORTS / "index.html",


for _rules in sorted(Path(workflow.basedir, "workflow", "rules").glob("*.smk")):
    include: str(_rules)
