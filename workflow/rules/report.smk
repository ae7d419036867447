# Report: one page per campaign that parses (reports/<campaign>.html, figures beside it), and
# the index of every campaign -- failed ones with their problems -- which also gathers the
# campaigns' identified.csv into data/processed/identified_parameters.csv and removes the pages
# of campaigns that are gone.


rule report_campaign:
    input:
        test_points=LAYOUT.test_points(C),
        ringdowns=LAYOUT.ringdowns(C),
        predictions=LAYOUT.predictions(C),
        identified=LAYOUT.identified(C),
        identification_points=LAYOUT.identification_points(C),
        model_curves=LAYOUT.curves(C),
        status=LAYOUT.status(C),
        campaign=LAYOUT.campaign_file(C),
        records=lambda wc: [str(p) for r in runs_of(wc.campaign)
                            for p in (LAYOUT.record_summary(wc.campaign, r),
                                      LAYOUT.record_h5(wc.campaign, r))],
    output:
        page=report(LAYOUT.page(C), caption="../report/campaign_page.rst", category="{campaign}"),
        figures=report(directory(LAYOUT.figures(C)), patterns=["{kind}-{i}.svg"],
                       caption="../report/figures.rst", category="{campaign}",
                       labels={"figure": "{kind} {i}"}),
    params:
        stamp=campaign_stamp,
        processed=lambda wc: str(LAYOUT.out(wc.campaign)),
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
    log:
        LAYOUT.log(C, "report"),
    resources:
        mem_mb=lambda wc, attempt: 2000 * attempt,
        runtime=lambda wc, attempt: 15 * attempt,
    script:
        "../scripts/make_campaign_report.py"


rule report_index:
    localrule: True
    input:
        rotors=expand(str(LAYOUT.rotor_table("{rotor}")), rotor=config["rotors"]),
        status=[str(LAYOUT.status(c)) for c in sorted(CAMPAIGNS)],
        pages=[str(LAYOUT.page(c)) for c in OK],
        identified=[str(LAYOUT.identified(c)) for c in OK],
        campaigns=[str(LAYOUT.campaign_file(c)) for c in OK],
    output:
        index=report(LAYOUT.index, caption="../report/index.rst", category="index"),
        identified=report(LAYOUT.identified_all, caption="../report/identified.rst",
                          category="identified parameters"),
    params:
        campaigns=sorted(CAMPAIGNS),
        unnamed=_json.dumps(UNNAMED, sort_keys=True),
        ok=OK,
        processed=str(LAYOUT.processed),
        reports=str(LAYOUT.reports),
    log:
        LAYOUT.processed / "logs" / "index.log",
    resources:
        mem_mb=lambda wc, attempt: 1000 * attempt,
        runtime=lambda wc, attempt: 5 * attempt,
    script:
        "../scripts/make_report.py"
