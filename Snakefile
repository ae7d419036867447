# smartrotor workflow: ingest -> process -> identify -> model -> report, a job per record where
# the work is per record and a job per campaign where it is per campaign.
#
# Run it with `make run` (the wrapper smartrotor.pipeline.runner: readable console, resume after
# an interruption, summary) or directly with `snakemake --cores 2`.  On a cluster:
# `snakemake --profile workflow/profiles/slurm` (README, "Running on a cluster").
from snakemake.utils import min_version, validate

min_version("9.0")

configfile: "config/config.yaml"
report: "workflow/report/workflow.rst"
validate(config, "workflow/schemas/config.schema.yaml")


# the rule files, in the order of the flow (common first: paths, the campaign table, helpers)
include: "workflow/rules/common.smk"
include: "workflow/rules/ingest.smk"
include: "workflow/rules/process.smk"
include: "workflow/rules/identify.smk"
include: "workflow/rules/model.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        LAYOUT.index,
        LAYOUT.identified_all,
        [p for c in OK for p in campaign_outputs(c)],
