# Model: each bundled rotor configuration validated into its parameter table (for the index),
# one job per campaign predicting every response test point with the coupled model
# (smartrotor.pipeline.predictions), and one evaluating it densely along each test series at
# the configured and the identified parameters (smartrotor.pipeline.curves).  Inputs are the campaign's tables, campaign.yaml and its
# rotor file, so editing a rotor reruns the campaigns that use it and nothing else.


rule validate_rotor:
    input:
        rotor=lambda wc: str(_campaigns.resolve_rotor_path(wc.rotor)),
        schema="workflow/schemas/rotor.schema.json",
    output:
        LAYOUT.rotor_table("{rotor}"),
    log:
        LAYOUT.processed / "_rotors" / "{rotor}.log",
    resources:
        mem_mb=lambda wc, attempt: 500 * attempt,
        runtime=lambda wc, attempt: 5 * attempt,
    script:
        "../scripts/validate_rotor.py"


rule predict_campaign:
    input:
        test_points=LAYOUT.test_points(C),
        identified=LAYOUT.identified(C),
        campaign=LAYOUT.campaign_file(C),
        rotor=rotor_input,
    output:
        report(LAYOUT.predictions(C), caption="../report/predictions.rst", category="{campaign}"),
    params:
        stamp=campaign_stamp,
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
    log:
        LAYOUT.log(C, "predict"),
    benchmark:
        LAYOUT.benchmark(C, "predict")
    resources:
        mem_mb=lambda wc, attempt: 2000 * attempt,
        runtime=lambda wc, attempt: 60 * attempt,
    script:
        "../scripts/predict_campaign.py"


rule curves_campaign:
    input:
        test_points=LAYOUT.test_points(C),
        identified=LAYOUT.identified(C),
        campaign=LAYOUT.campaign_file(C),
        rotor=rotor_input,
    output:
        report(LAYOUT.curves(C), caption="../report/model_curves.rst", category="{campaign}"),
    params:
        stamp=campaign_stamp,
        campaign_dir=lambda wc: str(LAYOUT.campaign(wc.campaign)),
        n_points=50,
    log:
        LAYOUT.log(C, "curves"),
    benchmark:
        LAYOUT.benchmark(C, "curves")
    resources:
        mem_mb=lambda wc, attempt: 2000 * attempt,
        runtime=lambda wc, attempt: 60 * attempt,
    script:
        "../scripts/make_model_curves.py"
