"""Validation of a campaign folder without running any analysis (``smartrotor check``).

:func:`check_campaign` lists every problem it finds, each a :class:`Problem` naming the file,
the run-sheet line and the key or channel:

- the folder name: usable as the campaign's identity (letters, digits, ``.``, ``_``, ``-``;
  not reserved);
- ``campaign.yaml``: safe YAML (no alias bomb, no key given twice, finite numbers), the schema
  (every violation), channels mapped twice, a ``name`` that differs from the folder name (a
  warning: the folder name is the campaign's identity);
- ``runsheet.csv``: the header (required columns, none twice), the schema of every row
  (finite numbers), repeated ``run_id`` or ``file``, unknown columns and extra cells (warnings);
- every record: its file inside the campaign folder and present, readable by its reader, the
  mapped channels the test needs present, their rates equal (or resampled on request) and
  within 1 % of the run sheet's or campaign's ``sample_rate_hz``, regular time bases, units the
  calibration can convert, calibrations monotonic over the ADC range (``adc_range``, else the
  samples), and what the reader noticed (a cut last line: warning); a record file with the
  same content as an earlier row's (``duplicate_record``).

It reads the records' headers and samples but computes no harmonic or damping.
"""

from __future__ import annotations

from pathlib import Path

from smartrotor.errors import ConfigError, RecordError, SmartrotorError
from smartrotor.records import quality as qc
from smartrotor.records.calibration import (
    apply_balance,
    apply_channel_calibration,
    calibrate,
    monotonic_problem,
)
from smartrotor.records.campaign import (
    CAMPAIGN_FILE,
    CampaignConfig,
    CampaignError,
    Problem,
    folder_name_problems,
    load_campaign,
    resolve_record_file,
    runsheet_problems,
)

__all__ = ["Problem", "check_campaign"]

_DRIVES = ("drive", "drive_s1", "drive_s2")


def check_campaign(folder: str | Path) -> list[Problem]:
    """Every problem of the campaign folder ``folder`` (empty list: nothing found).

    Parameters
    ----------
    folder : path
        A campaign folder (``campaign.yaml``, ``runsheet.csv``, records).

    Returns
    -------
    list of Problem
        Fatal problems and warnings, in the order: campaign file, run sheet, records.
    """
    folder = Path(folder)
    if not folder.is_dir():
        what = ("is a file, not a campaign folder" if folder.exists()
                else "campaign folder not found")
        return [Problem(str(folder), None, None, what)]
    problems: list[Problem] = folder_name_problems(folder.resolve())
    cfg: CampaignConfig | None = None
    try:
        cfg = load_campaign(folder)
        problems += list(cfg.warnings)
    except CampaignError as exc:
        problems += exc.problems
    except ConfigError as exc:  # pragma: no cover - load_campaign raises CampaignError
        problems.append(Problem(str(folder / CAMPAIGN_FILE), None, None, str(exc)))
    lines, sheet = runsheet_problems(folder)
    problems += sheet
    if cfg is None:
        return problems
    bad_lines = {p.line for p in sheet if p.fatal}
    seen: set[tuple] = set()
    contents: dict[str, tuple[int, str]] = {}     # SHA-256 -> (line, file) of its first row
    for line, row in lines:
        if line in bad_lines:
            continue
        copy = _same_content(folder, line, row, contents)
        if copy is not None:
            problems.append(copy)
            continue
        for p in _check_row(folder, cfg, line, row):
            key = (p.file, p.key, p.message)
            if key not in seen:
                seen.add(key)
                problems.append(p)
    return problems


def _same_content(folder: Path, line: int, row: dict,
                  contents: dict[str, tuple[int, str]]) -> Problem | None:
    """Return the problem of a row whose record file holds an earlier row's record (a copy).

    The pipeline fails such a row (``duplicate_record``: one record never stands for two test
    points); ``check`` says so before the run.  ``contents`` maps the SHA-256 of each record
    file seen to its first row.
    """
    import hashlib

    try:
        path = resolve_record_file(folder, row["file"])
        digest = hashlib.sha256()
        with open(path, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                digest.update(block)
    except (ConfigError, OSError, KeyError):
        return None                  # not there or not readable: the row's own check says so
    first = contents.setdefault(digest.hexdigest(), (line, str(row["file"])))
    if first[0] == line:
        return None
    return Problem(str(folder / "runsheet.csv"), line, "file",
                   f"duplicate_record: record file {row['file']!r} has the same content "
                   f"(SHA-256) as {first[1]!r} of line {first[0]}: one record per row (a copy "
                   "under another run id?)")


def _check_row(folder: Path, cfg: CampaignConfig, line: int, row: dict) -> list[Problem]:
    sheet = str(folder / "runsheet.csv")
    try:
        path = resolve_record_file(folder, row["file"])
    except ConfigError as exc:
        return [Problem(sheet, line, "file", str(exc))]
    if not path.is_file():
        return [Problem(sheet, line, "file", f"record file {row['file']!r} not found")]
    file = str(path)
    try:
        from smartrotor.records.registry import read_record

        record = read_record(path)
    except RecordError as exc:
        return [Problem(file, line, None, _strip(str(exc), file))]
    out: list[Problem] = []
    for note in record.notes:
        code, _, message = note.partition(": ")
        if code in qc.NOTE_WARNINGS:
            out.append(Problem(file, line, None, message, fatal=False))
    required = {"flap"}
    if row.get("test") == "response" and float(row.get("rpm") or 0) > 0:
        required.add("once_per_rev")
    wanted = set(cfg.channel_map.values()) if row.get("test") == "response" \
        else {"flap", *_DRIVES}
    labels: dict[str, str] = {}
    for canonical in sorted(required - set(cfg.channel_map.values())):
        out.append(Problem(str(folder / CAMPAIGN_FILE), None, "channels",
                           f"no channel is mapped to {canonical!r}, which run sheet line {line} "
                           f"({row.get('test')} at {row.get('rpm')} rpm) needs"))
    for key, canonical in cfg.channel_map.items():
        if canonical not in wanted:
            continue
        if not record.has(key):
            why = "not in the record"
            try:
                record.resolve(key)
            except RecordError as exc:  # listed, but not readable: say why
                if any(w in str(exc) for w in ("cannot be read", "holds text", "ambiguous")):
                    why = _strip(str(exc), file)
            out.append(Problem(file, line, key, f"mapped channel {key!r} ({canonical}) {why}",
                               fatal=canonical in required))
        else:
            labels[canonical] = record.resolve(key)
    if not labels:
        return out
    try:
        selected = record.select(list(labels.values()), resample=cfg.resample)
    except RecordError as exc:
        return out + [Problem(file, line, None, _strip(str(exc), file))]
    rate, source = cfg.expected_rate(row)
    for flag in (qc.check_sample_rate(selected.sample_rate_hz, rate, source)
                 + qc.check_timing(selected.info, rate)
                 + qc.check_lengths(selected.channels)):
        out.append(Problem(file, line, None if flag.channel == "*" else flag.channel,
                           f"{flag.code}: {flag.message}", flag.fatal))
    out += _calibration(cfg, record, selected, labels, file, line)
    return out


def _calibration(cfg: CampaignConfig, record, selected, labels: dict[str, str], file: str,
                 line: int) -> list[Problem]:
    from smartrotor.units import convert

    out: list[Problem] = []
    overrides = cfg.unit_overrides
    rails_cfg = cfg.data.get("adc_range", {})
    for canonical, label in labels.items():
        cal = cfg.calibration.get(canonical)
        key = next((k for k, v in cfg.channel_map.items() if v == canonical), label)
        unit = overrides.get(key, overrides.get(label, record.units.get(label, "")))
        values = selected.channels[label]
        if not canonical.startswith("balance_"):
            try:
                apply_channel_calibration(values[:2], unit, cal, canonical)
            except SmartrotorError as exc:
                out.append(Problem(file, line, label, str(exc)))
                continue
        if not cal:
            continue
        rails = rails_cfg.get(key)
        if rails is None:
            finite = values[values == values]
            if finite.size == 0:
                continue
            rails = [float(finite.min()), float(finite.max())]
        lo, hi = rails
        in_unit = cal.get("input_unit", "")
        if unit and in_unit:
            try:
                lo, hi = float(convert(lo, unit, in_unit)), float(convert(hi, unit, in_unit))
            except SmartrotorError:
                continue
        problem = monotonic_problem(cal, lo, hi)
        if problem:
            out.append(Problem(str(Path(cfg.folder) / CAMPAIGN_FILE), None,
                               f"calibration/{canonical}",
                               f"calibration_not_monotonic: channel {label!r}: {problem}"))
    balance = cfg.calibration.get("balance")
    bridges = sorted(c for c in labels if c.startswith("balance_"))
    if balance and bridges:
        # the whole balance calibration on the first samples: matrix, bridge units, load units
        # (a 'units: [lb, ...]' or an 'input_unit: degC' failed every record in the run)
        inputs = {c: selected.channels[labels[c]][:2] for c in bridges}
        units = {}
        for c in bridges:
            key = next((k for k, v in cfg.channel_map.items() if v == c), labels[c])
            units[c] = overrides.get(key, overrides.get(labels[c],
                                                        record.units.get(labels[c], "")))
        try:
            if len(bridges) == 3:
                apply_balance(inputs, units, balance)
            else:
                calibrate(inputs, units, {"balance": balance})
        except SmartrotorError as exc:
            out.append(Problem(str(Path(cfg.folder) / CAMPAIGN_FILE), None,
                               "calibration/balance", str(exc)))
    return out


def _strip(message: str, file: str) -> str:
    """Return ``message`` without the file name in front (the Problem names the file)."""
    prefix = f"{file}: "
    return message[len(prefix):] if message.startswith(prefix) else message
