# Process: one job per campaign aggregating the per-record summaries into test_points.csv
# (response records) and ringdowns.csv (ring-downs).  Failed records appear with their status,
# quality flags and error message.


rule process_campaign:
    input:
        runsheet=f"{SIG_RAW}/{{campaign}}/runsheet.csv",
        summaries=lambda wc: [f"{SIG_PROCESSED}/{wc.campaign}/records/{r}.json"
                              for r in SIG_RUNS[wc.campaign]],
    output:
        test_points=f"{SIG_PROCESSED}/{{campaign}}/test_points.csv",
        ringdowns=f"{SIG_PROCESSED}/{{campaign}}/ringdowns.csv",
    params:
        campaign_dir=lambda wc: f"{SIG_RAW}/{wc.campaign}",
        records_dir=lambda wc: f"{SIG_PROCESSED}/{wc.campaign}/records",
    wildcard_constraints:
        campaign=r"[^/]+",
    script:
        "../scripts/process_campaign.py"


rule signal_all:
    input:
        SIG_CAMPAIGN_TARGETS,
