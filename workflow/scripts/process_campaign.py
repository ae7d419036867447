# Thin Snakemake script: aggregate a campaign (see smartrotor.records.pipeline.aggregate_campaign).
from smartrotor.records.pipeline import aggregate_campaign

sm = snakemake  # noqa: F821 - injected by Snakemake
aggregate_campaign(sm.params.campaign_dir, sm.params.records_dir, sm.output.test_points,
                   sm.output.ringdowns)
