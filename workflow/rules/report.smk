# The HTML report: reports/index.html (rotor configurations, campaigns, identified parameters).

rule report_index:
    input:
        rotors=expand(str(PROCESSED / "rotors" / "{rotor}.json"), rotor=config["rotors"]),
        campaigns=SIG_CAMPAIGN_TARGETS,
        predictions=MODEL_TARGETS,
        identified=IDENTIFIED,
        pages=[REPORTS / f"{c}.html" for c in SIG_CAMPAIGNS],
    output:
        REPORTS / "index.html",
    script:
        "../scripts/make_report.py"


rule report_campaign:
    input:
        test_points=f"{SIG_PROCESSED}/{{campaign}}/test_points.csv",
        ringdowns=f"{SIG_PROCESSED}/{{campaign}}/ringdowns.csv",
        predictions=f"{SIG_PROCESSED}/{{campaign}}/predictions.csv",
        identified=IDENTIFIED,
    output:
        page=REPORTS / "{campaign}.html",
        figures=directory(REPORTS / "figures" / "{campaign}"),
    params:
        processed=lambda wc: f"{SIG_PROCESSED}/{wc.campaign}",
    wildcard_constraints:
        campaign=r"(?!index$)[^/]+",
    script:
        "../scripts/make_campaign_report.py"
