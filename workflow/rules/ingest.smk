# Ingest: a campaign's status (campaign.yaml and run sheet parse?), then one job per record:
# read -> quality gates -> calibrate -> HDF5 -> harmonics / damping -> summary JSON.
#
# A bad record does not fail its job: the summary says status: failed and why.  A row whose
# file is missing or leaves the campaign folder still gets its job (it has no raw input then)
# and fails with that reason; when the file appears, the changed input reruns it.  The row is
# a param, so editing one row reruns that record only; campaign.yaml is an input of every record.
# The size and time of the raw file and campaign.yaml are a param too (``stamp``): a file
# replaced by one with an *older* time (``cp -p``, an unpacked archive) is re-ingested, which
# Snakemake's mtime trigger alone would not do.  The other rules carry the same stamp of the
# raw files they read.


rule check_campaign:
    localrule: True
    input:
        campaign_inputs,
        rotor_input,
    output:
        LAYOUT.status(C),
    params:
        stamp=status_stamp,
    log:
        LAYOUT.log(C, "check"),
    resources:
        mem_mb=lambda wc, attempt: 500 * attempt,
        runtime=lambda wc, attempt: 5 * attempt,
    script:
        "../scripts/check_campaign.py"


rule ingest_record:
    input:
        raw=lambda wc: (_campaigns.record_input(CAMPAIGNS[wc.campaign], wc.run_id)
                        if wc.campaign in CAMPAIGNS else []),
        campaign=LAYOUT.campaign_file(C),
    output:
        h5=LAYOUT.record_h5(C, RUN),
        summary=LAYOUT.record_summary(C, RUN),
    params:
        row=run_row,
        stamp=record_stamp,
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
    log:
        LAYOUT.log(C, "ingest-" + RUN),
    benchmark:
        LAYOUT.benchmark(C, "ingest-" + RUN)
    resources:
        mem_mb=lambda wc, attempt: 1000 * attempt,
        runtime=lambda wc, attempt: 10 * attempt,
    script:
        "../scripts/ingest_record.py"
