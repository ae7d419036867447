"""Campaign folders: ``campaign.yaml`` + ``runsheet.csv`` + records, validated by JSON schemas.

The format is documented for users in ``data/raw/README.md``; the schemas ship with the package
(``smartrotor/data/schemas/``) so validation works from an installed package.
"""

from __future__ import annotations

import csv
import json
import math
import posixpath
import re
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from smartrotor.errors import ConfigError
from smartrotor.records.text import decode_text
from smartrotor.units import yes_no
from smartrotor.yamlload import safe_loader

CAMPAIGN_FILE = "campaign.yaml"
RUNSHEET_FILE = "runsheet.csv"

#: canonical channel names a record may carry after the channel map
CANONICAL = ("flap", "once_per_rev", "drive", "drive_s1", "drive_s2", "thrust", "flap_moment",
             "torque", "balance_1", "balance_2", "balance_3")

RUNSHEET_COLUMNS = ("run_id", "file", "test", "series", "rpm", "excitation_hz", "voltage_rms",
                    "ac_bias", "collective_deg", "bearing", "notes", "sample_rate_hz",
                    "pressure_mbar")
#: run-sheet columns a run sheet may leave out (blank or absent: not given)
OPTIONAL_COLUMNS = ("sample_rate_hz", "pressure_mbar")
_NUMERIC = ("rpm", "excitation_hz", "voltage_rms", "ac_bias", "collective_deg", "sample_rate_hz",
            "pressure_mbar")
#: a campaign folder name, a run id: letters, digits, ``.``, ``_``, ``-`` (first alphanumeric)
NAME_PATTERN = r"[A-Za-z0-9][A-Za-z0-9._-]*"
_NAME = re.compile(rf"^{NAME_PATTERN}$")
#: folder names that would collide with the pipeline's own files (``reports/index.html``,
#: ``data/processed/logs/``, ``data/processed/identified_parameters.csv``)
RESERVED = frozenset({"index", "logs", "identified_parameters.csv"})
#: most YAML nodes ``campaign.yaml`` may expand to, every use of an alias counted (a bomb of
#: nested aliases is refused before it is built)
MAX_YAML_NODES = 100_000
#: longest message of one problem [characters] (a schema message quotes the offending value)
MAX_MESSAGE = 400


@dataclass(frozen=True)
class Problem:
    """One problem found in a campaign folder.

    Attributes
    ----------
    file : str
        The file it concerns (``campaign.yaml``, ``runsheet.csv``, a record).
    line : int or None
        Line of the run sheet (the header is line 1), or None.
    key : str or None
        Key of ``campaign.yaml``, run-sheet column or record channel, or None.
    message : str
        What is wrong.
    fatal : bool
        False for a warning (the campaign is processed all the same).
    """

    file: str
    line: int | None
    key: str | None
    message: str
    fatal: bool = True

    def __post_init__(self) -> None:
        if len(self.message) > MAX_MESSAGE:
            object.__setattr__(self, "message", self.message[:MAX_MESSAGE - 5] + " ...")

    def __str__(self) -> str:
        where = self.file + (f" line {self.line}" if self.line is not None else "")
        key = f": {self.key!r}" if self.key else ""
        return f"{where}{key}: {self.message}" + ("" if self.fatal else " (warning)")

    def as_dict(self) -> dict[str, Any]:
        """Plain mapping (for JSON)."""
        return {"file": self.file, "line": self.line, "key": self.key, "message": self.message,
                "fatal": self.fatal}


#: longest campaign name or run id (a record's outputs are ``<run_id>.h5`` and ``.json``: well
#: within the 255-byte file-name limit of common file systems)
MAX_NAME = 100
#: a name ending in a part repeated 20 times or more: Snakemake takes such a wildcard value for
#: an infinite recursion and refuses to plan the job (``PeriodicWildcardError``)
_PERIODIC = re.compile(r"(.+?)\1{19,}$")


def name_problem(name: str) -> str | None:
    """Return why ``name`` cannot be a campaign folder name or run id (None: it can).

    Letters, digits, ``.``, ``_``, ``-`` (:data:`NAME_PATTERN`), at most :data:`MAX_NAME`
    characters, and not ending in a part repeated 20 times or more (``run-000...0`` with twenty
    zeros), which the workflow engine cannot plan a job for.
    """
    if not _NAME.match(name):
        return "letters, digits, '.', '_', '-' only, starting with a letter or digit"
    if len(name) > MAX_NAME:
        return f"at most {MAX_NAME} characters (it has {len(name)})"
    if _PERIODIC.search(name):
        return ("it ends in a part repeated 20 times or more, which the workflow engine "
                "(Snakemake) takes for an infinite recursion")
    return None


def valid_name(name: str) -> bool:
    """Tell whether ``name`` is a usable campaign folder name or run id (:func:`name_problem`)."""
    return name_problem(name) is None


def folder_name_problems(folder: str | Path) -> list[Problem]:
    """Return the problem of a folder's name if the pipeline cannot use it (else ``[]``).

    The folder name is the campaign's identity and part of every output path: letters, digits,
    ``.``, ``_``, ``-`` (starting with a letter or digit), and none of :data:`RESERVED`.
    """
    folder = Path(folder)
    name = folder.name
    if name in RESERVED:
        why = f"folder name {name!r} is reserved (the pipeline's own files use it)"
    elif (problem := name_problem(name)) is not None:
        why = f"folder name {name!r} is not usable: {problem} (rename the folder)"
    else:
        return []
    return [Problem(str(folder), None, None, why)]


class CampaignError(ConfigError):
    """Every problem of a campaign file at once (``problems``); one per line in ``str()``."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


@lru_cache(maxsize=4)
def load_schema(name: str) -> dict[str, Any]:
    """Return a bundled JSON schema (``campaign`` or ``runsheet``).

    The run sheet's ``file`` column gets the pattern of the registered record suffixes
    (:func:`smartrotor.records.registry.file_pattern`), so the schema cannot drift from the
    readers.
    """
    res = resources.files("smartrotor").joinpath("data", "schemas", f"{name}.schema.json")
    schema = json.loads(res.read_text(encoding="utf8"))
    if name == "runsheet":
        from smartrotor.records.registry import file_pattern

        file = schema["properties"]["file"]
        schema["properties"]["file"] = {"type": "string", "minLength": 1,
                                        "description": file["description"],
                                        "allOf": [{"pattern": file_pattern()}]}
    return schema


def schema_problems(instance: Any, schema_name: str, file: str,
                    line: int | None = None) -> list[Problem]:
    """Every schema violation of ``instance`` (one :class:`Problem` each, naming its key)."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(load_schema(schema_name))
    errors = sorted(validator.iter_errors(instance),
                    key=lambda e: [str(p) for p in e.absolute_path])
    out = []
    seen: set[str] = set()
    for err in errors:
        key = "/".join(str(p) for p in err.absolute_path)
        if err.validator == "required":      # name the property that is missing
            missing = re.match(r"^'([^']+)' is a required property", err.message)
            if missing:
                key = f"{key}/{missing.group(1)}" if key else missing.group(1)
        if key and key in seen:              # one problem per key (an if/then repeats it)
            continue
        seen.add(key)
        message = err.message
        types = err.validator_value if err.validator == "type" else None
        if types == "boolean" or (isinstance(types, list) and "boolean" in types):
            message = (f"{err.instance!r} is not a yes/no value (true/false, yes/no, y/n, 1/0, "
                       "on/off)")
        out.append(Problem(file, line, key or "(top level)", message))
    return out


def _validate(instance: Any, schema_name: str, where: str, line: int | None = None) -> None:
    problems = schema_problems(instance, schema_name, where, line)
    if problems:
        raise CampaignError(problems)


@dataclass(frozen=True)
class CampaignConfig:
    """A validated ``campaign.yaml``.

    Attributes
    ----------
    name : str
        Campaign name: the folder name (a differing ``name:`` in the file is ignored with a
        warning, see :attr:`warnings`).
    folder : pathlib.Path
        The campaign folder.
    data : dict
        The validated YAML content.
    warnings : tuple of Problem
        Non-fatal problems of ``campaign.yaml`` (listed by :func:`check_campaign`).
    """

    name: str
    folder: Path
    data: dict[str, Any]
    warnings: tuple[Problem, ...] = field(default=())

    @property
    def unit_overrides(self) -> dict[str, str]:
        """File channel name → unit to use instead of the unit written in the file."""
        return {str(k): str(v) for k, v in self.data.get("units", {}).items()}

    @property
    def phase_reference(self) -> str | None:
        """Canonical channel the phases refer to (None: ``drive``, else ``drive_s1``)."""
        return self.data.get("phase_reference")

    @property
    def resample(self) -> bool:
        """Resample mapped channels of different rates to the highest (else refuse them)."""
        return bool(self.data.get("resample", False))

    def expected_rate(self, row: dict[str, Any]) -> tuple[float | None, str]:
        """Return the rate a record must have [Hz] and who says so.

        The run-sheet row's ``sample_rate_hz`` if given, else the campaign's (its default and
        cross-check); ``(None, "")`` when neither gives one.
        """
        value = row.get("sample_rate_hz")
        if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0:
            return float(value), "the run sheet's sample_rate_hz"
        if self.sample_rate_hz:
            return self.sample_rate_hz, "campaign.yaml sample_rate_hz"
        return None, ""

    @property
    def sample_rate_hz(self) -> float | None:
        """Default sample rate of the records [Hz], a cross-check of each file's."""
        value = self.data.get("sample_rate_hz")
        return float(value) if value is not None else None

    @property
    def channel_map(self) -> dict[str, str]:
        """File channel name → canonical name."""
        return dict(self.data["channels"])

    @property
    def calibration(self) -> dict[str, Any]:
        """Calibration entries per canonical channel (and ``balance``)."""
        return dict(self.data.get("calibration", {}))

    @property
    def rotor(self) -> str:
        """The rotor the campaign names: a bundled name (``froude``, ``mach``) or a YAML path.

        Resolved to a file by :func:`smartrotor.pipeline.campaigns.rotor_file` (records know no
        rotors).
        """
        return str(self.data["rotor"])

    @property
    def synthetic(self) -> bool:
        """True if the campaign's records were generated rather than measured."""
        return bool(self.data.get("synthetic", False))


def _yaml_children(node: Any) -> list[Any]:
    import yaml

    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def _yaml_graph_problems(root: Any, where: str) -> list[Problem]:
    """Problems of a composed YAML document before it is built.

    A recursive alias, more than :data:`MAX_YAML_NODES` nodes once the aliases are expanded
    (an alias bomb), and a key given twice in one mapping (YAML would keep the last silently).
    Iterative: any depth, any number of aliases, in time linear in the document.
    """
    import yaml

    sizes: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[Any, bool]] = [(root, False)]
    problems: list[Problem] = []
    while stack:
        node, done = stack.pop()
        key = id(node)
        children = _yaml_children(node)
        if done:
            on_path.discard(key)
            sizes[key] = 1 + sum(sizes[id(c)] for c in children)
            if sizes[key] > MAX_YAML_NODES:
                return [Problem(where, None, None,
                                f"more than {MAX_YAML_NODES} values once its aliases are "
                                "expanded (an alias bomb?); write the values out")]
            continue
        if key in sizes:
            continue
        on_path.add(key)
        stack.append((node, True))
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for k, _ in node.value:
                if isinstance(k, yaml.ScalarNode) and k.tag != "tag:yaml.org,2002:merge":
                    line = k.start_mark.line + 1
                    if k.value in seen:
                        problems.append(Problem(where, None, k.value,
                                                f"key {k.value!r} given twice (lines "
                                                f"{seen[k.value]} and {line}); YAML would "
                                                "keep the last silently"))
                    else:
                        seen[k.value] = line
        for child in children:
            if id(child) in on_path:
                return [Problem(where, None, None, "an alias refers to a value that contains "
                                "it (a recursive structure)")]
            if id(child) not in sizes:
                stack.append((child, False))
    return problems


def _non_finite(data: Any) -> list[str]:
    """Key paths of the non-finite numbers (``.nan``, ``.inf``) in a YAML document's data."""
    out: list[str] = []
    stack: list[tuple[str, Any]] = [("", data)]
    while stack:
        path, value = stack.pop()
        if isinstance(value, float) and not math.isfinite(value):
            out.append(path or "(top level)")
        elif isinstance(value, dict):
            stack += [(f"{path}/{k}" if path else str(k), v) for k, v in value.items()]
        elif isinstance(value, list):
            stack += [(f"{path}/{i}" if path else str(i), v) for i, v in enumerate(value)]
    return sorted(out)


def read_yaml(path: str | Path, where: str | None = None) -> Any:
    """Read a YAML file safely: plain data only, bounded, keys unique.

    ``!!python/...`` tags are refused (safe loading), and so are alias bombs, recursive
    aliases, structures nested too deeply to read and keys given twice in one mapping.

    Parameters
    ----------
    path : path
        The file.
    where : str, optional
        The file as named in the problems (default ``str(path)``).

    Raises
    ------
    CampaignError
        Naming the file (and the key given twice), with the reason.
    """
    import yaml

    where = where or str(path)
    try:
        text = decode_text(Path(path).read_bytes())[0]
        loader = safe_loader(fast=False)
        root = yaml.compose(text, Loader=loader)
        if root is None:
            return None
        problems = _yaml_graph_problems(root, where)
        if problems:
            raise CampaignError(problems)
        return yaml.load(text, Loader=loader)
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        msg = " ".join(str(exc).split())
        raise CampaignError([Problem(where, None, None, f"not valid YAML ({msg})")]) from exc
    except RecursionError as exc:
        raise CampaignError([Problem(where, None, None, "not readable: values nested too "
                                     "deeply")]) from exc
    except OSError as exc:
        raise CampaignError([Problem(where, None, None, f"not readable ({exc})")]) from exc


def load_campaign(folder: str | Path) -> CampaignConfig:
    """Read and validate ``<folder>/campaign.yaml``.

    Raises
    ------
    CampaignError
        (a :class:`~smartrotor.errors.ConfigError`) listing every problem, each naming the file
        and key: the file missing, not YAML, or each schema violation.
    """
    folder = Path(folder)
    path = folder / CAMPAIGN_FILE
    where = str(path)
    outside = outside_problem(folder, path) if path.is_symlink() else None
    if outside:
        raise CampaignError([Problem(where, None, None, f"{CAMPAIGN_FILE} {outside}")])
    if not path.is_file():
        raise CampaignError([Problem(where, None, None, "campaign file not found")])
    data = read_yaml(path, where)
    if not isinstance(data, dict):
        raise CampaignError([Problem(where, None, None,
                                     "must be a mapping of keys to values")])
    problems = [Problem(where, None, key, "not a finite number") for key in _non_finite(data)]
    problems += schema_problems(data, "campaign", where)
    channels = data.get("channels")
    if isinstance(channels, dict):
        problems += [Problem(where, None, f"channels/{k}", f"channel name {k!r} is not text "
                             "(quote it in campaign.yaml)") for k in channels
                     if not isinstance(k, str) or not k.strip()]
        targets = list(channels.values())
        dupes = sorted({str(t) for t in targets if targets.count(t) > 1})
        if dupes:
            problems.append(Problem(where, None, "channels",
                                    f"canonical name(s) {dupes} mapped twice"))
    ref = data.get("phase_reference")
    if ref and isinstance(channels, dict) and ref not in channels.values():
        problems.append(Problem(where, None, "phase_reference",
                                f"{ref!r} is not mapped in 'channels'"))
    if problems:
        raise CampaignError(problems)
    warnings = []
    if isinstance(channels, dict):
        # a key that names no mapped channel is a typo ('Hal') or the rails of an unused DAQ
        # channel: said, so that a typo does not switch a channel's checks off unseen
        for section in ("adc_range", "units"):
            entries = data.get(section)
            if isinstance(entries, dict):
                warnings += [Problem(where, None, f"{section}/{k}",
                                     f"{k!r} names no channel of 'channels' (mapped: "
                                     f"{', '.join(map(str, channels))}): its {section} applies "
                                     "to nothing (a typo?)", fatal=False)
                             for k in entries if k not in channels]
        # a calibration is keyed by canonical name: one for no mapped channel is not applied
        mapped = {str(v) for v in channels.values()}
        calibration = data.get("calibration")
        if isinstance(calibration, dict):
            for k in calibration:
                used = any(m.startswith("balance_") for m in mapped) if k == "balance" \
                    else k in mapped
                if not used:
                    warnings.append(Problem(
                        where, None, f"calibration/{k}",
                        f"calibration of {k!r}, but no channel of 'channels' is mapped to it "
                        f"(mapped: {', '.join(sorted(mapped))}): it applies to nothing (a "
                        "typo?)", fatal=False))
    given = data.get("name")
    if given is not None and str(given) != folder.name:
        warnings.append(Problem(where, None, "name",
                                f"name {given!r} differs from the folder name "
                                f"{folder.name!r}; the folder name is the campaign's identity",
                                fatal=False))
    return CampaignConfig(name=folder.name, folder=folder, data=data, warnings=tuple(warnings))


#: characters a file the workflow tracks cannot contain (Snakemake: ``{wildcard}``, ``<pathvar>``)
WORKFLOW_RESERVED = "{}<>"


def resolve_record_file(campaign_folder: str | Path, file: str, where: str = "") -> Path:
    """Path of a run sheet's ``file`` inside its campaign folder.

    The path must be relative, without ``..``, and its real path (symbolic links resolved) must
    lie inside the campaign folder's real path.

    Parameters
    ----------
    campaign_folder : path
        The campaign folder.
    file : str
        The run sheet's ``file`` value.
    where : str
        Who asks, for the message (``runsheet.csv line 4``).

    Raises
    ------
    ConfigError
        Naming ``where`` and the file, if the path leaves the campaign folder or contains a
        character of :data:`WORKFLOW_RESERVED`.
    """
    folder = Path(campaign_folder)
    prefix = f"{where}: " if where else ""
    text = str(file or "").strip()
    if not text:
        raise ConfigError(f"{prefix}'file' is empty")
    rel = Path(text.replace("\\", "/"))
    if rel.is_absolute() or text.startswith(("/", "\\")) or re.match(r"^[A-Za-z]:", text):
        raise ConfigError(f"{prefix}file {text!r} is an absolute path; give it relative to the "
                          f"campaign folder {folder}")
    if ".." in rel.parts:
        raise ConfigError(f"{prefix}file {text!r} leaves the campaign folder ('..')")
    marks = sorted(set(text) & set(WORKFLOW_RESERVED))
    if marks:
        raise ConfigError(f"{prefix}file {text!r} contains {' '.join(marks)}: the workflow "
                          f"reads braces as wildcards and <name> as a path variable "
                          f"(Snakemake), so it cannot track this file; rename it")
    problem = outside_problem(folder, folder / rel)
    if problem:
        raise ConfigError(f"{prefix}file {text!r} {problem}")
    return folder / rel


def outside_problem(folder: str | Path, path: str | Path) -> str | None:
    """Why ``path`` (in ``folder``) cannot be read as a file of the campaign, or None.

    Its real path (symbolic links resolved) must lie inside the folder's real path; a loop of
    symbolic links is named as such (Python raises RuntimeError or OSError for it).
    """
    try:
        base = Path(folder).resolve()
        target = Path(path).resolve()
    except (RuntimeError, OSError) as exc:
        return f"cannot be resolved: a loop of symbolic links ({exc})"
    if target != base and base not in target.parents:
        return (f"resolves to {target}, outside the campaign folder {base} (a symbolic link "
                "pointing out?)")
    return None


def coerce_row(raw: dict[str, str]) -> dict[str, Any]:
    """Convert one run-sheet CSV row (strings) to typed values; blank numbers become None."""
    row: dict[str, Any] = {}
    for key, value in raw.items():
        if key is None:
            continue
        key = key.strip()
        text = (value or "").strip()
        if key in _NUMERIC:
            if text == "":
                row[key] = None
            else:
                try:
                    number = float(text)
                except ValueError:
                    number = None
                # left as text (the schema names it): not a number, or nan / inf
                row[key] = number if number is not None and math.isfinite(number) else text
        elif key == "bearing":
            flag = yes_no(text)
            row[key] = None if text == "" else (text if flag is None else flag)
        else:
            row[key] = text
    if row.get("ac_bias") is None and "ac_bias" in row:
        row["ac_bias"] = 1.0
    return row


def read_runsheet_lines(path: str | Path) -> list[tuple[int, dict[str, Any]]]:
    """Typed run-sheet rows with their line numbers (header = line 1; tolerant, not validated).

    Blank lines and lines starting with ``#`` are skipped.
    """
    out = []
    for i, raw in _raw_lines(path):
        if _blank(raw):
            continue
        row = coerce_row(raw)
        extra = raw.get(None)  # type: ignore[call-overload]
        if extra and any((c or "").strip() for c in extra):
            row[EXTRA_CELLS] = len(extra)
        out.append((i, row))
    return out


#: key of a typed row that had more cells than the header has columns (their number)
EXTRA_CELLS = "_extra_cells"


def _blank(raw: dict[Any, Any]) -> bool:
    """Tell whether a CSV row has no text in any cell (``,,,,``: a spreadsheet's empty row)."""
    for value in raw.values():
        cells = value if isinstance(value, list) else [value]
        if any((c or "").strip() for c in cells):
            return False
    return True


def _raw_lines(path: str | Path) -> list[tuple[int, dict[Any, Any]]]:
    """CSV rows (strings) of a run sheet with their line numbers; blank and ``#`` lines skipped.

    Decoded as the records are (:func:`~smartrotor.records.text.decode_text`: UTF-8, a
    byte-order mark dropped; UTF-16 with its mark; else Windows-1252, Excel's plain "CSV").
    """
    path = Path(path)
    try:
        text = decode_text(path.read_bytes())[0]
    except OSError as exc:
        raise ConfigError(f"{path}: run sheet not readable ({exc})") from exc
    numbered = [(i, ln) for i, ln in enumerate(text.splitlines(keepends=True), start=1)
                if ln.strip() and not ln.lstrip().startswith("#")]
    if not numbered:
        return []
    reader = csv.DictReader([ln for _, ln in numbered])
    out = []
    first = 1                 # a row's first line: the one after the previous row's last
    for raw in reader:        # (a quoted cell may hold a line break: a row of two lines)
        out.append((numbered[min(first, len(numbered) - 1)][0], raw))
        first = reader.line_num
    return out


def _header(path: Path) -> list[str]:
    """Column names of a run sheet (its first line that is neither blank nor a comment)."""
    for line in decode_text(Path(path).read_bytes())[0].splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            return [c.strip() for c in next(csv.reader([line]))]
    return []


def record_key(file: Any) -> str:
    """Return the record a run sheet's ``file`` names, spelled one way (to find repeats)."""
    text = str(file or "").strip().replace("\\", "/")
    return posixpath.normpath(text) if text else ""


def read_runsheet_rows(path: str | Path) -> list[dict[str, Any]]:
    """Read a run sheet into typed rows without validating them (tolerant; for listing runs)."""
    return [row for _, row in read_runsheet_lines(path)]


def row_problems(row: dict[str, Any], file: str, line: int | None = None) -> list[Problem]:
    """Every schema problem of one typed run-sheet row (each naming its column)."""
    cells = row.get(EXTRA_CELLS)
    row = {k: v for k, v in row.items() if k != EXTRA_CELLS}
    problems = schema_problems(row, "runsheet", file, line)
    if cells:
        problems.append(Problem(file, line, None, f"{cells} cell(s) more than the header has "
                                "columns (ignored; a comma in a cell needs quotes)",
                                fatal=False))
    run_id = row.get("run_id")
    if isinstance(run_id, str) and _NAME.match(run_id) and (why := name_problem(run_id)):
        problems.append(Problem(file, line, "run_id", f"run_id {run_id[:40]!r}"
                                f"{'...' if len(run_id) > 40 else ''} is not usable: {why}"))
    return problems


def validate_row(row: dict[str, Any], where: str, line: int | None = None) -> dict[str, Any]:
    """Validate one typed run-sheet row against the schema; return it.

    Raises
    ------
    CampaignError
        Listing every offending column, naming ``where`` (file and run).
    """
    problems = [p for p in row_problems(row, where, line) if p.fatal]
    if problems:
        raise CampaignError(problems)
    return row


def runsheet_problems(folder: str | Path) -> tuple[list[tuple[int, dict[str, Any]]],
                                                   list[Problem]]:
    """Rows of ``<folder>/runsheet.csv`` and every problem of them.

    Schema problems of every row, repeated ``run_id``, and ``file`` paths that leave the
    campaign folder.
    """
    path = Path(folder) / RUNSHEET_FILE
    where = str(path)
    outside = outside_problem(folder, path) if path.is_symlink() else None
    if outside:
        return [], [Problem(where, None, None, f"{RUNSHEET_FILE} {outside}")]
    if not path.is_file():
        return [], [Problem(where, None, None, "run sheet not found")]
    try:
        lines = read_runsheet_lines(path)
    except ConfigError as exc:
        return [], [Problem(where, None, None, str(exc))]
    header = _header(path)
    if not lines:
        return [], [Problem(where, None, None, "run sheet has no rows")]
    missing = [c for c in load_schema("runsheet")["required"] if c not in header]
    if missing:
        hint = next((f"; its cells are separated by {name}, not commas"
                     for sep, name in ((";", "semicolons"), ("\t", "tabs"))
                     if len(header) == 1 and sep in header[0]), "")
        return [], [Problem(where, 1, ", ".join(missing),
                            f"the header lacks the required column(s) {', '.join(missing)}"
                            f"{hint} (columns: {', '.join(RUNSHEET_COLUMNS)}; see "
                            "data/raw/README.md)")]
    twice = sorted({c for c in header if c and header.count(c) > 1})
    if twice:
        return [], [Problem(where, 1, ", ".join(twice),
                            f"the header names the column(s) {', '.join(twice)} twice")]
    problems: list[Problem] = []
    # columns the pipeline does not know: said once, on the header line; a column without a
    # name whose cells are all blank (a spreadsheet's trailing empty columns) is no problem
    for key in dict.fromkeys(c for c in header if c not in RUNSHEET_COLUMNS):
        if not str(key or "").strip():
            if any(str(row.get(key) or "").strip() for _, row in lines):
                problems.append(Problem(where, 1, None, "a column without a name in the header "
                                        "holds values (ignored)", fatal=False))
            continue
        problems.append(Problem(where, 1, key, "unknown run-sheet column (ignored; columns: "
                                f"{', '.join(RUNSHEET_COLUMNS)})", fatal=False))
    for i, row in lines:
        problems += row_problems(row, where, i)
        if isinstance(row.get("file"), str) and row["file"]:
            try:
                resolve_record_file(folder, row["file"])
            except ConfigError as exc:
                problems.append(Problem(where, i, "file", str(exc)))
    for i, key, message in repeated_rows(lines, folder):
        problems.append(Problem(where, i, key, message))
    return lines, sorted(problems, key=lambda p: p.line or 0)


def repeated_rows(lines: list[tuple[int, dict[str, Any]]],
                  folder: str | Path | None = None) -> list[tuple[int, str, str]]:
    """Rows that repeat an earlier row's ``run_id`` or ``file``: ``(line, column, message)``.

    Only the first row of a run id or record file is processed; a later one is a failed row
    (one record never stands for two test points, two records never for one run).  Run ids
    that differ in case only count as the same (their outputs ``<run_id>.h5`` would be one file
    on case-insensitive file systems); with ``folder``, two names of one file (a symbolic link
    beside its target, two hard links) count as the same record.
    """
    out = []
    ids: dict[str, tuple[int, str]] = {}
    files: dict[str, int] = {}
    inodes: dict[tuple[int, int], str] = {}
    for i, row in lines:
        run_id = row.get("run_id")
        if isinstance(run_id, str) and run_id:
            seen = ids.get(run_id.casefold())
            if seen is not None:
                same = "" if seen[1] == run_id else f" (as {seen[1]!r}: case does not count)"
                out.append((i, "run_id", f"run_id {run_id!r} is not unique (also on line "
                            f"{seen[0]}{same})"))
                continue
            ids[run_id.casefold()] = (i, run_id)
        key = record_key(row.get("file"))
        if key and folder is not None:
            try:
                path = resolve_record_file(folder, str(row.get("file")))
                key = str(path.resolve())
                st = path.stat()            # a hard link: another name, the same file
                key = inodes.setdefault((st.st_dev, st.st_ino), key)
            except (ConfigError, OSError):
                pass
        if key:
            if key in files:
                out.append((i, "file", f"file {row['file']!r} is also the record of line "
                            f"{files[key]}: one record per row"))
            else:
                files[key] = i
    return out


def read_runsheet(folder: str | Path) -> list[dict[str, Any]]:
    """Read and validate ``<folder>/runsheet.csv``: every row, unique ``run_id``, files inside.

    Raises
    ------
    CampaignError
        Listing every problem of every row (file, line, column).
    """
    lines, problems = runsheet_problems(folder)
    fatal = [p for p in problems if p.fatal]
    if fatal:
        raise CampaignError(fatal)
    return [row for _, row in lines]


def list_campaigns(raw_dir: str | Path) -> list[str]:
    """Names of the campaign folders (those holding a campaign.yaml) under ``raw_dir``, sorted."""
    raw = Path(raw_dir)
    if not raw.is_dir():
        return []
    return sorted(p.name for p in raw.iterdir() if (p / CAMPAIGN_FILE).is_file())


def list_runs(folder: str | Path) -> dict[str, dict[str, Any]]:
    """Run id → typed run-sheet row, tolerant of bad rows (the first of a repeated run_id wins).

    Rows without a usable run_id are skipped here; the campaign aggregation reports them.
    """
    path = Path(folder) / RUNSHEET_FILE
    if not path.is_file() or (path.is_symlink() and outside_problem(folder, path)):
        return {}
    runs: dict[str, dict[str, Any]] = {}
    for row in read_runsheet_rows(path):
        run_id = str(row.get("run_id") or "")
        if valid_name(run_id) and run_id not in runs:
            runs[run_id] = row
    return runs
