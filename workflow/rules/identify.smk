# Identify: one job per campaign -> data/processed/<campaign>/identified.csv and
# identification_points.csv (zeta from the bench ring-downs, mu from the response test points
# with the coupled model and from ring-downs with the hinge loaded; smartrotor.pipeline.
# identify).  The gather into identified_parameters.csv is done by the index (report.smk), so
# a new record reruns its own campaign's identification only.


rule identify_campaign:
    input:
        test_points=LAYOUT.test_points(C),
        ringdowns=LAYOUT.ringdowns(C),
        ringdown_records=lambda wc: [
            str(LAYOUT.record_h5(wc.campaign, r)) for r in runs_of(wc.campaign)
            if CAMPAIGNS[wc.campaign].runs[r].get("test") == "ringdown"],
        campaign=LAYOUT.campaign_file(C),
        rotor=rotor_input,
    output:
        identified=report(LAYOUT.identified(C), caption="../report/identified.rst",
                          category="{campaign}"),
        points=LAYOUT.identification_points(C),
    params:
        stamp=campaign_stamp,
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
        processed_dir=lambda wc: str(LAYOUT.out(wc.campaign)),
    log:
        LAYOUT.log(C, "identify"),
    benchmark:
        LAYOUT.benchmark(C, "identify")
    resources:
        mem_mb=lambda wc, attempt: 2000 * attempt,
        runtime=lambda wc, attempt: 120 * attempt,
    script:
        "../scripts/identify_campaign.py"
