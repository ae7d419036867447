# The HTML report: reports/index.html (rotor configurations, campaigns, identified parameters).

rule report_index:
    input:
        rotors=expand(str(PROCESSED / "rotors" / "{rotor}.json"), rotor=config["rotors"]),
        campaigns=SIG_CAMPAIGN_TARGETS,
        predictions=MODEL_TARGETS,
        identified=IDENTIFIED,
    output:
        REPORTS / "index.html",
    script:
        "../scripts/make_report.py"
