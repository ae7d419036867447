"""Campaign folders as the pipeline sees them: the table of campaigns, their paths, their rotor.

Three things live here, shared by the Snakemake rules (``workflow/rules/common.smk``), the run
wrapper (:mod:`smartrotor.pipeline.runner`) and the report:

- :class:`Layout` -- the one path vocabulary of the pipeline's inputs and outputs
  (``data/raw/<campaign>/``, ``data/processed/<campaign>/...``, ``reports/...``);
- :func:`campaign_table` -- every folder under ``data/raw/`` as a :class:`CampaignEntry`: a
  campaign that parses (its ``campaign.yaml`` and run sheet) and the runs the workflow makes a
  job of, or a *failed campaign* with every problem that stops it.  It never raises: whatever a
  user writes in ``data/raw/`` becomes data (problems), not an exception;
- :func:`rotor_file` -- the rotor configuration file a campaign names (the records package
  reads campaigns but knows no rotors).

The folder name is the campaign's identity (``campaign.yaml``'s ``name`` is ignored with a
warning when it differs, see :func:`smartrotor.records.campaign.load_campaign`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from smartrotor.config import BUNDLED, resolve_rotor_path
from smartrotor.errors import ConfigError, SmartrotorError
from smartrotor.fileio import write_json
from smartrotor.records.campaign import (
    CAMPAIGN_FILE,
    NAME_PATTERN,
    RESERVED,
    RUNSHEET_FILE,
    CampaignConfig,
    CampaignError,
    Problem,
    folder_name_problems,
    load_campaign,
    read_yaml,
    repeated_rows,
    resolve_record_file,
    runsheet_problems,
    valid_name,
)

__all__ = ["NAME_PATTERN", "RESERVED", "CampaignEntry", "Layout", "campaign_entry",
           "campaign_problems", "campaign_table", "file_stamps", "record_input", "record_stamp",
           "rotor_file",
           "rotor_input", "rotor_problems", "usable_name", "valid_name", "write_status"]


@dataclass(frozen=True)
class Layout:
    """Where the pipeline reads and writes (the one path vocabulary).

    Every method takes the campaign (and run) name; pass ``"{campaign}"`` / ``"{run_id}"`` to get
    a Snakemake wildcard pattern.

    Parameters
    ----------
    raw, processed, reports : path
        ``data/raw``, ``data/processed``, ``reports``.
    """

    raw: Path = Path("data/raw")
    processed: Path = Path("data/processed")
    reports: Path = Path("reports")

    def __post_init__(self) -> None:
        for name in ("raw", "processed", "reports"):
            object.__setattr__(self, name, Path(getattr(self, name)))

    def campaign(self, c: str) -> Path:
        """Return the campaign's raw folder."""
        return self.raw / c

    def campaign_file(self, c: str) -> Path:
        """``campaign.yaml``."""
        return self.raw / c / CAMPAIGN_FILE

    def runsheet(self, c: str) -> Path:
        """``runsheet.csv``."""
        return self.raw / c / RUNSHEET_FILE

    def out(self, c: str) -> Path:
        """Return the campaign's processed folder."""
        return self.processed / c

    def status(self, c: str) -> Path:
        """``status.json``: whether the campaign parses, and every problem that stops it."""
        return self.processed / c / "status.json"

    def record_h5(self, c: str, run: str) -> Path:
        """Calibrated record (HDF5)."""
        return self.processed / c / "records" / f"{run}.h5"

    def record_summary(self, c: str, run: str) -> Path:
        """Per-record summary (JSON)."""
        return self.processed / c / "records" / f"{run}.json"

    def test_points(self, c: str) -> Path:
        """``test_points.csv``."""
        return self.processed / c / "test_points.csv"

    def ringdowns(self, c: str) -> Path:
        """``ringdowns.csv``."""
        return self.processed / c / "ringdowns.csv"

    def identified(self, c: str) -> Path:
        """``identified.csv``: the campaign's identified parameters."""
        return self.processed / c / "identified.csv"

    def identification_points(self, c: str) -> Path:
        """``identification_points.csv``: what each test point and ring-down contributed."""
        return self.processed / c / "identification_points.csv"

    def predictions(self, c: str) -> Path:
        """``predictions.csv``."""
        return self.processed / c / "predictions.csv"

    def curves(self, c: str) -> Path:
        """``model_curves.csv``: the model along each test series."""
        return self.processed / c / "model_curves.csv"

    def log(self, c: str, name: str) -> Path:
        """Log file of one job of a campaign."""
        return self.processed / c / "logs" / f"{name}.log"

    def benchmark(self, c: str, name: str) -> Path:
        """Snakemake benchmark file of one job of a campaign."""
        return self.processed / c / "benchmarks" / f"{name}.tsv"

    def rotor_table(self, rotor: str) -> Path:
        """Parameter table of a bundled rotor (JSON)."""
        return self.processed / "_rotors" / f"{rotor}.json"

    @property
    def identified_all(self) -> Path:
        """``identified_parameters.csv``: every campaign's identified parameters."""
        return self.processed / "identified_parameters.csv"

    def page(self, c: str) -> Path:
        """``reports/<campaign>.html``."""
        return self.reports / f"{c}.html"

    def figures(self, c: str) -> Path:
        """``reports/figures/<campaign>/``."""
        return self.reports / "figures" / c

    @property
    def index(self) -> Path:
        """``reports/index.html``."""
        return self.reports / "index.html"


@dataclass(frozen=True)
class CampaignEntry:
    """One folder under ``data/raw/`` as the workflow sees it.

    Attributes
    ----------
    name : str
        The folder name: the campaign's identity.
    folder : Path
    ok : bool
        True if ``campaign.yaml`` and the run sheet parse: the workflow ingests, identifies,
        predicts and reports it.  False: a failed campaign (only its status is written).
    problems : tuple of Problem
        The fatal problems that make it fail, then the warnings.
    runs : dict
        Run id -> typed run-sheet row, for every row that gets a job (a valid, unique run id).
    config : CampaignConfig or None
    """

    name: str
    folder: Path
    ok: bool
    problems: tuple[Problem, ...] = ()
    runs: dict[str, dict[str, Any]] = field(default_factory=dict)
    config: CampaignConfig | None = None

    def as_dict(self) -> dict[str, Any]:
        """Return the status written to ``status.json``."""
        rotor = None
        if self.config is not None:
            rotor = self.config.rotor
        return {"campaign": self.name, "status": "ok" if self.ok else "failed",
                "synthetic": bool(self.config.synthetic) if self.config else False,
                "rotor": rotor, "n_runs": len(self.runs),
                "problems": [p.as_dict() for p in self.problems]}


def usable_name(name: str) -> bool:
    """Tell whether a folder name can be a campaign's identity (valid, not reserved).

    A folder with any other name is a failed campaign that gets no job: its problem is listed
    by the index and the summary from :func:`campaign_entry` directly.

    Parameters
    ----------
    name : str
        The folder name.
    """
    return valid_name(name) and name not in RESERVED


def campaign_entry(folder: str | Path) -> CampaignEntry:
    """Read one campaign folder into a :class:`CampaignEntry`; never raises.

    Parameters
    ----------
    folder : path
        A folder under ``data/raw/``.
    """
    folder = Path(folder)
    try:
        return _campaign_entry(folder)
    except Exception as exc:  # a bug must not stop the other campaigns; it is reported
        why = f"internal error reading the campaign ({type(exc).__name__}: {exc})"
        return CampaignEntry(folder.name, folder, False,
                             (Problem(str(folder), None, None, why),))


def _campaign_entry(folder: Path) -> CampaignEntry:
    name = folder.name
    named = folder_name_problems(folder)
    if named:
        return CampaignEntry(name, folder, False, tuple(named))
    problems: list[Problem] = []
    config = None
    try:
        config = load_campaign(folder)
        problems += [p for p in config.warnings]
    except CampaignError as exc:
        problems += exc.problems
    except SmartrotorError as exc:
        problems.append(Problem(str(folder / CAMPAIGN_FILE), None, None, str(exc)))
    if config is not None:
        problems += rotor_problems(config)
    lines, sheet = runsheet_problems(folder)
    structural = [p for p in sheet if p.line in (None, 1) and p.fatal]   # not a table
    problems += structural
    fatal = [p for p in problems if p.fatal]
    warnings = [p for p in problems if not p.fatal]
    if fatal or config is None:
        return CampaignEntry(name, folder, False, tuple(fatal + warnings), {}, config)
    repeated = {line for line, _, _ in repeated_rows(lines, folder)}
    runs: dict[str, dict[str, Any]] = {}
    for line, row in lines:
        run_id = row.get("run_id")
        if isinstance(run_id, str) and valid_name(run_id) and line not in repeated:
            runs[run_id] = row
    return CampaignEntry(name, folder, True, tuple(warnings), runs, config)


def campaign_table(raw_dir: str | Path) -> list[CampaignEntry]:
    """Every campaign folder under ``raw_dir`` (sorted by name); never raises.

    A campaign folder is any sub-folder that is not hidden (``.name``); one without a
    ``campaign.yaml`` is a failed campaign saying so.

    Parameters
    ----------
    raw_dir : path
        The folder of campaign folders (``data/raw``).
    """
    raw = Path(raw_dir)
    if not raw.is_dir():
        return []
    folders = sorted(p for p in raw.iterdir() if p.is_dir() and not p.name.startswith("."))
    return [campaign_entry(p) for p in folders]


def write_status(entry: CampaignEntry, path: str | Path) -> Path:
    """Write a campaign's ``status.json`` (atomically).

    Parameters
    ----------
    entry : CampaignEntry
        The campaign.
    path : path
        The file to write.
    """
    return write_json(path, entry.as_dict())


def record_input(entry: CampaignEntry, run_id: str) -> list[str]:
    """Return the raw file of a run as a job input: ``[]`` if missing or outside the campaign.

    The ingest job then runs without it and reports the record as failed (file not found, or
    the path that leaves the campaign); when the file appears, the changed input reruns it.

    Parameters
    ----------
    entry : CampaignEntry
        The campaign.
    run_id : str
        The run sheet's ``run_id``.
    """
    return _record_file(entry.folder, entry.runs.get(run_id, {}))


def _record_file(folder: Path, row: dict[str, Any]) -> list[str]:
    try:
        path = resolve_record_file(folder, row.get("file"))
    except ConfigError:
        return []
    return [str(path)] if path.is_file() else []


def record_stamp(folder: str | Path, row: dict[str, Any]) -> str:
    """:func:`file_stamps` of a run's raw file (if present) and its ``campaign.yaml``.

    The ingest job's ``stamp`` param (taken when Snakemake plans the run) and the check of
    :func:`smartrotor.pipeline.ingest.process_run` that the files it reads are those that were
    planned, unchanged while it reads them (a record still being copied in).

    Parameters
    ----------
    folder : path
        The campaign folder.
    row : dict
        The run's run-sheet row (its ``file``).
    """
    folder = Path(folder)
    return file_stamps([*_record_file(folder, row), folder / CAMPAIGN_FILE])


def file_stamps(paths: list[str | Path]) -> str:
    """Size and modification time [ns] of each file, as one string (a job's param).

    Snakemake's ``mtime`` trigger reruns a job only when an input is *newer* than its output;
    a record replaced by a different file with an older time (``cp -p``, an unpacked archive)
    would leave the old numbers standing.  As a param, any change of a file's size or time
    reruns the job (and a missing file reads ``missing``).

    Parameters
    ----------
    paths : list of path
    """
    out = []
    for path in paths:
        try:
            st = Path(path).stat()
            out.append(f"{path}:{st.st_size}:{st.st_mtime_ns}")
        except OSError:
            out.append(f"{path}:missing")
    return ";".join(out)


def rotor_file(campaign: CampaignConfig) -> Path:
    """File of the rotor a campaign names.

    A bundled configuration (``froude``, ``mach``) or a YAML file inside the campaign folder,
    given relative to it (:func:`smartrotor.records.campaign.resolve_record_file`).

    Raises
    ------
    ConfigError
        If the path leaves the campaign folder (:func:`rotor_problems` fails such a campaign).

    Parameters
    ----------
    campaign : CampaignConfig
    """
    spec = campaign.rotor
    if spec in BUNDLED:
        return resolve_rotor_path(spec)
    # spelled as the record files are (back-slashes, blanks around it), and inside the folder
    return resolve_record_file(campaign.folder, spec, f"{campaign.folder / CAMPAIGN_FILE}: rotor")


def rotor_problems(campaign: CampaignConfig) -> list[Problem]:
    """Problems of the rotor a campaign names (``[]``: a bundled name or a good rotor file).

    A rotor file must be given relative to the campaign folder and lie inside it (symbolic
    links resolved), like a record file; it must exist, be safe YAML
    (:func:`smartrotor.records.campaign.read_yaml`) and load as a rotor configuration.

    Parameters
    ----------
    campaign : CampaignConfig
    """
    from smartrotor.config import load_rotor

    where = str(campaign.folder / CAMPAIGN_FILE)
    spec = campaign.rotor
    if spec in BUNDLED:
        return []
    try:
        path = resolve_record_file(campaign.folder, spec, "rotor")
    except ConfigError as exc:
        message = str(exc).replace("rotor: file", "rotor file", 1)
        return [Problem(where, None, "rotor", f"{message}; name a bundled rotor "
                        f"({', '.join(BUNDLED)}) or a rotor YAML inside the campaign folder")]
    if not path.is_file():
        return [Problem(where, None, "rotor", f"rotor file {spec!r} not found in the campaign "
                        f"folder (or name a bundled rotor: {', '.join(BUNDLED)})")]
    try:
        read_yaml(path)
        load_rotor(path)
    except CampaignError as exc:
        return [Problem(where, None, "rotor", f"rotor file {spec!r}: {p.message}")
                for p in exc.problems]
    except SmartrotorError as exc:
        return [Problem(where, None, "rotor", f"rotor file {spec!r}: {exc}")]
    return []


def campaign_problems(folder: str | Path) -> list[Problem]:
    """Every problem of a campaign folder, as ``smartrotor check`` lists them.

    :func:`smartrotor.records.check.check_campaign` (folder name, campaign file, run sheet,
    records), with the problems of the rotor the campaign names (:func:`rotor_problems`; the
    records package knows no rotors) after those of the campaign file.

    Parameters
    ----------
    folder : path
        A campaign folder.
    """
    from smartrotor.records.check import check_campaign

    folder = Path(folder)
    problems = check_campaign(folder)
    try:
        config = load_campaign(folder)
    except SmartrotorError:
        return problems
    rotor = rotor_problems(config)
    where = str(folder / CAMPAIGN_FILE)
    n = 0
    while n < len(problems) and problems[n].file in (where, str(folder.resolve())):
        n += 1
    model = [] if rotor else model_range_problems(config, problems)
    return problems[:n] + rotor + problems[n:] + model


def model_range_problems(config: CampaignConfig, known: list[Problem] = ()) -> list[Problem]:
    """Warnings for run-sheet rows whose conditions the model will refuse (nothing is solved).

    The operating-point checks of :func:`smartrotor.physics.condition.operating_point` —
    collective within ±30°, drive frequency 1 Hz-10 kHz, rpm 0 or at least 1, vacuum pressure
    1-5 mbar — on every response row that has no fatal problem of its own (``known``): the
    records would be analysed, and every prediction of the row would name the same problem.

    Parameters
    ----------
    config : CampaignConfig
        The campaign (its rotor must load).
    known : list of Problem
        Problems already found (rows with a fatal one are skipped).
    """
    from smartrotor.config import load_rotor
    from smartrotor.physics.condition import operating_point
    from smartrotor.physics.environment import atmosphere
    from smartrotor.pipeline.points import conditions

    try:
        rotor = load_rotor(rotor_file(config))
    except SmartrotorError:
        return []
    sheet = str(config.folder / RUNSHEET_FILE)
    bad_lines = {p.line for p in known if p.fatal and p.file == sheet}
    lines, _ = runsheet_problems(config.folder)
    out = []
    for line, row in lines:
        if line in bad_lines or row.get("test") != "response":
            continue
        try:
            cond, _ = operating_point(rotor, **conditions(row, config.data["facility"]))
            atmosphere(cond.environment, cond.pressure)
        except SmartrotorError as exc:
            out.append(Problem(sheet, line, None, f"the model will refuse this test point: "
                               f"{exc} (its record is analysed; its prediction says this)",
                               fatal=False))
    return out


def rotor_input(entry: CampaignEntry) -> list[str]:
    """Return the rotor file of a campaign as a job input.

    ``[]`` if it does not exist or is not a bundled rotor or a file inside the campaign folder
    (:func:`rotor_problems` fails such a campaign).

    Parameters
    ----------
    entry : CampaignEntry
        The campaign.
    """
    if entry.config is None:
        return []
    spec = entry.config.rotor
    try:
        path = resolve_rotor_path(spec) if spec in BUNDLED else \
            resolve_record_file(entry.folder, spec)
    except ConfigError:
        return []
    return [str(path)] if path.is_file() else []
