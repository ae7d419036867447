# Paths, the campaign table and helpers shared by every rule file.
#
# Resources: every rule states its mem_mb [MB] and runtime [min] as a function of `attempt`
# (a retried job gets twice as much; workflow/profiles/slurm sets retries: 1) -- the one source
# of the figures (measured peaks in the README, "Running on a cluster").  Cheap rules that only
# read small tables (check_campaign, report_index) are local rules: no queue on a cluster.
#
# The campaign table is read once per Snakemake invocation from data/raw/ and never raises
# (smartrotor.pipeline.campaigns.campaign_table): a campaign whose campaign.yaml or run sheet
# does not parse is a *failed campaign* -- only its status.json is written, and the index and
# the console summary list its problems; the other campaigns run to the end.

import json as _json

from smartrotor.pipeline import campaigns as _campaigns

LAYOUT = _campaigns.Layout(config["raw_dir"], config["processed_dir"], config["reports_dir"])
_TABLE = _campaigns.campaign_table(LAYOUT.raw)
#: folders whose name can be a campaign's identity (a path of the outputs): each gets a status
CAMPAIGNS = {entry.name: entry for entry in _TABLE if _campaigns.usable_name(entry.name)}
#: folders with a name no output path can carry (spaces, unicode, reserved): failed campaigns
#: without a job, their problems passed to the index as a param
UNNAMED = [entry.as_dict() for entry in _TABLE if not _campaigns.usable_name(entry.name)]
#: campaigns that parse: the ones the workflow ingests, identifies, predicts and reports
OK = sorted(name for name, entry in CAMPAIGNS.items() if entry.ok)

C = "{campaign}"
RUN = "{run_id}"


wildcard_constraints:
    campaign=_campaigns.NAME_PATTERN,
    run_id=_campaigns.NAME_PATTERN,


def runs_of(campaign):
    """Run ids of a campaign that get an ingest job."""
    return sorted(CAMPAIGNS[campaign].runs) if campaign in CAMPAIGNS else []


def campaign_outputs(campaign):
    """Every file of a campaign that a lab reads, requested by the rule `all`.

    Requested, a deleted one is made again (and what depends on it after it): Snakemake (since
    7.8) leaves a deleted intermediate file alone while what depends on it is up to date, so a
    deleted identified.csv stayed missing and the run said "up to date".
    """
    runs = runs_of(campaign)
    return [str(p) for p in (LAYOUT.status(campaign), LAYOUT.test_points(campaign),
                             LAYOUT.ringdowns(campaign), LAYOUT.identified(campaign),
                             LAYOUT.identification_points(campaign),
                             LAYOUT.predictions(campaign), LAYOUT.curves(campaign),
                             LAYOUT.page(campaign),
                             *(LAYOUT.record_h5(campaign, r) for r in runs),
                             *(LAYOUT.record_summary(campaign, r) for r in runs))]


def campaign_inputs(wildcards):
    """campaign.yaml (and the run sheet) of a campaign, those that exist."""
    return [str(p) for p in (LAYOUT.campaign_file(wildcards.campaign),
                             LAYOUT.runsheet(wildcards.campaign)) if p.is_file()]


def rotor_input(wildcards):
    """The rotor file of a campaign (so editing it reruns that campaign's model jobs)."""
    entry = CAMPAIGNS.get(wildcards.campaign)
    return _campaigns.rotor_input(entry) if entry is not None else []


def run_row(wildcards):
    """A run's run-sheet row, as JSON (a param: a changed row reruns only that record)."""
    entry = CAMPAIGNS.get(wildcards.campaign)
    row = entry.runs.get(wildcards.run_id, {}) if entry is not None else {}
    return _json.dumps(row, sort_keys=True)


def record_stamp(wildcards):
    """Size and time of a run's raw file and campaign.yaml (a param: a replaced file reruns)."""
    entry = CAMPAIGNS.get(wildcards.campaign)
    if entry is None:
        return _campaigns.file_stamps([LAYOUT.campaign_file(wildcards.campaign)])
    # the ingest job checks that the files it reads still have this stamp (process_run)
    return _campaigns.record_stamp(entry.folder, entry.runs.get(wildcards.run_id, {}))


def campaign_stamp(wildcards):
    """Size and time of campaign.yaml and the rotor file (a param, as above)."""
    return _campaigns.file_stamps([LAYOUT.campaign_file(wildcards.campaign),
                                   *rotor_input(wildcards)])


def status_stamp(wildcards):
    """Size and time of campaign.yaml, the run sheet and the rotor file (a param, as above)."""
    return _campaigns.file_stamps([*campaign_inputs(wildcards), *rotor_input(wildcards)])


def runsheet_stamp(wildcards):
    """Size and time of the run sheet (a param, as above)."""
    return _campaigns.file_stamps([LAYOUT.runsheet(wildcards.campaign)])
