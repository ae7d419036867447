# Process: one job per campaign aggregating the per-record summaries into test_points.csv
# (response records) and ringdowns.csv (ring-downs).  Every run-sheet row gets a row: failed
# records appear with their status, quality flags and error message.


rule process_campaign:
    input:
        runsheet=LAYOUT.runsheet(C),
        summaries=lambda wc: [str(LAYOUT.record_summary(wc.campaign, r))
                              for r in runs_of(wc.campaign)],
    output:
        test_points=report(LAYOUT.test_points(C), caption="../report/test_points.rst",
                           category="{campaign}"),
        ringdowns=report(LAYOUT.ringdowns(C), caption="../report/ringdowns_table.rst",
                         category="{campaign}"),
    params:
        stamp=runsheet_stamp,
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
        records_dir=lambda wc: str(LAYOUT.out(wc.campaign) / "records"),
    log:
        LAYOUT.log(C, "process"),
    resources:
        mem_mb=lambda wc, attempt: 1000 * attempt,
        runtime=lambda wc, attempt: 10 * attempt,
    script:
        "../scripts/process_campaign.py"
