"""Per-record processing (read → check → calibrate → store → analyse) and per-campaign tables.

:func:`process_run` never raises for a bad record: it writes the record's HDF5 file and summary
JSON with ``status: failed`` and the message, so a workflow carries on with the other records.
:func:`aggregate_campaign` writes ``test_points.csv`` and ``ringdowns.csv``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor._version import __version__
from smartrotor.errors import ConfigError, InputError, RecordError, SmartrotorError
from smartrotor.fileio import csv_cell, write_csv, write_json
from smartrotor.pipeline.campaigns import record_stamp
from smartrotor.records import quality as qc
from smartrotor.records.calibration import calibrate
from smartrotor.records.campaign import (
    RUNSHEET_COLUMNS,
    RUNSHEET_FILE,
    CampaignConfig,
    list_runs,
    load_campaign,
    name_problem,
    read_runsheet_lines,
    repeated_rows,
    resolve_record_file,
    validate_row,
)
from smartrotor.records.record import Record
from smartrotor.records.registry import read_record
from smartrotor.records.store import write_record_h5

HUB_LOADS = {"thrust": "N", "flap_moment": "Nm", "torque": "Nm"}
N_REV = 10


def _fatal(record: Record, flags: list[qc.Flag]) -> None:
    bad = [f for f in flags if f.fatal]
    if bad:
        f = bad[0]
        more = f" (and {len(bad) - 1} more fatal: {', '.join(b.code for b in bad[1:])})" \
            if len(bad) > 1 else ""
        raise RecordError(f"{record.source}: channel {f.channel!r}: {f.code}: {f.message}{more}")


def map_channels(
    record: Record, cfg: CampaignConfig, required: set[str]
) -> tuple[dict[str, np.ndarray], dict[str, str], dict[str, str], list[qc.Flag]]:
    """Apply the channel map: canonical → raw samples, units, file channel names; flags.

    Units are the file's, or campaign.yaml's ``units`` override of the file channel.  The
    channels of ``record`` that are not mapped are ignored (see :func:`unmapped_channels`).

    Parameters
    ----------
    record : Record
        The record as read from its file.
    cfg : CampaignConfig
        The campaign (its channel map and unit overrides).
    required : set of str
        Canonical channels the test needs (a missing one is a fatal flag).
    """
    resolved: dict[str, str | None] = {}
    for key in cfg.channel_map:
        try:
            resolved[key] = record.resolve(key)
        except RecordError:
            resolved[key] = None
    flags = qc.check_channels(record.names, cfg.channel_map, required, resolved)
    overrides = cfg.unit_overrides
    raw, units, labels = {}, {}, {}
    for key, canonical in cfg.channel_map.items():
        full = resolved[key]
        if full is None:
            continue
        raw[canonical] = record.channels[full]
        override = overrides.get(key, overrides.get(full))
        units[canonical] = override if override is not None else record.units.get(full, "")
        labels[canonical] = full
    return raw, units, labels, flags


def unmapped_channels(record: Record, labels: dict[str, str]) -> list[str]:
    """Channels of the file that the campaign does not map (listed, never checked)."""
    used = set(labels.values())
    return [k for k in record.info if k not in used]


def _tone_dict(name: str, t: Any, scale: float, unit: str, ref_phase: float | None) -> dict:
    from smartrotor.signal.harmonics import wrap_deg

    phase = wrap_deg(t.phase_deg - ref_phase) if ref_phase is not None else float("nan")
    return {f"{name}_amplitude_{unit}": t.amplitude * scale,
            f"{name}_phase_deg": phase,
            f"{name}_mean_{unit}": t.mean * scale}


DRIVES = ("drive", "drive_s1", "drive_s2")


def reference_drive(ch: dict[str, np.ndarray], preferred: str | None = None) -> str | None:
    """Return the drive channel phases refer to (None without a drive).

    ``preferred`` (campaign ``phase_reference``) if present, else ``drive``, else ``drive_s1``,
    else ``drive_s2``.
    """
    if preferred and preferred in ch:
        return preferred
    return next((d for d in DRIVES if d in ch), None)


def _pulse_check(edges: np.ndarray, channel: str, rpm: float,
                 min_revs: int) -> tuple[float | None, float, list[qc.Flag]]:
    """Measured rpm, pulse irregularity and flags of a record's 1/rev edges.

    At a run sheet's rpm > 0: the pulse present, regular, ``min_revs`` revolutions, the speed
    as on the run sheet (:func:`~smartrotor.records.quality.check_pulse`).  At rpm 0: fatal
    ``rpm_mismatch`` if the pulse shows ``min_revs`` regular revolutions (the point would be
    modelled at rest: no centrifugal load, no hinge friction).
    """
    from smartrotor.signal import harmonics as hm

    measured = hm.rotor_speed_rpm(edges) if edges.size >= 2 else None
    irr = hm.pulse_irregularity(edges) if edges.size >= 2 else float("inf")
    if rpm > 0:
        return measured, irr, qc.check_pulse(edges.size, irr, channel, max(edges.size - 1, 0),
                                             min_revs, rpm, measured)
    if edges.size - 1 >= min_revs and irr <= qc.PULSE_IRREGULAR_WARN:
        return measured, irr, [qc.Flag("rpm_mismatch", channel,
                                       f"run sheet rpm 0, but the 1/rev pulse shows "
                                       f"{edges.size - 1} regular revolutions at "
                                       f"{measured:.5g} rpm", True)]
    return measured, irr, []


def analyse_response(
    ch: dict[str, np.ndarray], fs: float, t0: float, row: dict[str, Any], min_revs: int,
    labels: dict[str, str], phase_reference: str | None = None,
) -> tuple[dict[str, Any], list[qc.Flag]]:
    """Harmonic analysis of a steady-excitation record (calibrated SI channels).

    Parameters
    ----------
    ch : dict of ndarray
        Calibrated channels by canonical name (flap [rad], loads [N, N m], drive [V]).
    fs : float
        Sample rate [Hz].
    t0 : float
        Time of the first sample [s].
    row : dict
        The run-sheet row (``rpm`` [rpm], ``excitation_hz`` [Hz], ...).
    min_revs : int
        Fewest whole revolutions accepted.
    labels : dict of str
        File channel name of each canonical channel (for messages).
    phase_reference : str, optional
        Canonical drive channel the phases are relative to (default ``drive``, else
        ``drive_s1``).

    Returns
    -------
    results : dict
        Measured rpm, drive frequency, flap and hub-load amplitudes and phases, n/rev content.
    flags : list of Flag
        Quality findings.

    Raises
    ------
    RecordError
        If a channel the analysis needs is absent (naming it).
    """
    from smartrotor.signal import harmonics as hm

    flags: list[qc.Flag] = []
    res: dict[str, Any] = {}
    rpm = float(row.get("rpm") or 0.0)
    edges = None
    if rpm > 0:
        pulse_label = labels.get("once_per_rev", "once_per_rev")
        if "once_per_rev" not in ch:
            flags.append(qc.Flag("missing_channel", "once_per_rev",
                                 f"rpm {rpm:g} needs the 1/rev pulse, but no channel mapped to "
                                 "'once_per_rev' is in the record", True))
            return res, flags
        e = hm.pulse_edges(ch["once_per_rev"], fs, t0)
        measured, irr, pulse_flags = _pulse_check(e, pulse_label, rpm, min_revs)
        flags += pulse_flags
        if any(f.fatal for f in flags):
            return res, flags
        edges = e
        res["measured_rpm"] = measured
        res["n_revolutions"] = int(e.size - 1)
        res["pulse_irregularity"] = irr
    elif "once_per_rev" in ch:
        e = hm.pulse_edges(ch["once_per_rev"], fs, t0)
        flags += _pulse_check(e, labels.get("once_per_rev", "once_per_rev"), 0.0, min_revs)[2]
        if any(f.fatal for f in flags):
            return res, flags
    f_nom = row.get("excitation_hz")
    drive_name = reference_drive(ch, phase_reference)
    f_an = float(f_nom) if f_nom else float("nan")
    ref = None
    if drive_name:
        label = labels.get(drive_name, drive_name)
        f_drive = hm.dominant_frequency(ch[drive_name], fs)
        res["drive_frequency_hz"] = f_drive
        res["phase_reference"] = drive_name
        flags += qc.check_drive_frequency(f_drive, f_nom, label)
        if any(f.fatal for f in flags):
            return res, flags
        f_an = f_drive
        dt = hm.tone(ch[drive_name], fs, f_an, edges, N_REV, t0_s=t0)
        ref = dt.phase_deg
        res["drive_amplitude_V"] = dt.amplitude
        flags += qc.check_voltage(dt.amplitude, row.get("voltage_rms"), row.get("ac_bias"),
                                  label, drive_name)
    if not math.isfinite(f_an) or f_an <= 0:
        flags.append(qc.Flag("missing_channel", "drive",
                             "no drive channel and no excitation_hz: frequency unknown", True))
        return res, flags
    res["analysis_frequency_hz"] = f_an
    ft = hm.tone(ch["flap"], fs, f_an, edges, N_REV, t0_s=t0)
    res.update(_tone_dict("flap", ft, 180.0 / math.pi, "deg", ref))
    loads = []
    for name, unit in HUB_LOADS.items():
        if name not in ch:
            continue
        try:
            res.update(_tone_dict(name, hm.tone(ch[name], fs, f_an, edges, N_REV, t0_s=t0),
                                  1.0, unit, ref))
            loads.append((name, unit))
        except InputError as exc:
            # an optional load channel too broken to analyse (e.g. NaN after 40 ms): the
            # record's flap result stands, the load is not reported, the flag names it
            label = labels.get(name, name)
            flags.append(qc.Flag("nonfinite", label, f"load channel {label!r} not analysed: "
                                 f"{exc}"))
    # --- noise floor of the harmonic estimates: the error bars of the report (issue #15) ---
    from smartrotor.signal.noise import tone_noise
    drive_phase_std = tone_noise(ch[drive_name], fs, f_an, edges, N_REV, t0_s=t0).phase_std_deg \
        if drive_name else 0.0
    for name, unit, scale in [("flap", "deg", 180.0 / math.pi), *((k, u, 1.0) for k, u in
                                                                 loads)]:
        if name in ch:
            nz = tone_noise(ch[name], fs, f_an, edges, N_REV, t0_s=t0)
            res[f"{name}_amplitude_std_{unit}"] = nz.amplitude_std * scale
            res[f"{name}_phase_std_deg"] = math.hypot(nz.phase_std_deg, drive_phase_std)
    # --- end of the noise floor ---
    if edges is not None:
        nr = hm.nrev_harmonics(ch["flap"], fs, edges, N_REV, t0_s=t0)
        res["flap_nrev"] = [{"n": int(n), "amplitude_deg": float(np.degrees(a)),
                             "phase_deg": float(p)}
                            for n, a, p in zip(nr.n, nr.amplitude, nr.phase_deg, strict=True)]
        harmonic = f_an / (res["measured_rpm"] / 60.0)
        if abs(harmonic - round(harmonic)) < 0.01 and 1 <= round(harmonic) <= N_REV:
            res["excitation_harmonic"] = int(round(harmonic))
            res["flap_phase_pulse_deg"] = float(nr.phase_deg[int(round(harmonic)) - 1])
    return res, flags


def analyse_ringdown(
    ch: dict[str, np.ndarray], fs: float, row: dict[str, Any],
    phase_reference: str | None = None, labels: dict[str, str] | None = None,
    pulse: tuple[np.ndarray, float, float, str] | None = None,
) -> tuple[dict[str, Any], list[qc.Flag]]:
    """Damping analysis of a free-decay record (flap in rad).

    The decay starts after the drive (the reference drive channel, if mapped) is cut; the run
    sheet's ``excitation_hz`` of a ring-down is the drive frequency before the cut.  With a
    1/rev pulse mapped, the rotor speed is measured and held against the run sheet's
    (``rpm_mismatch``; a loaded ring-down's friction moment scales with rpm²).  A bench
    ring-down (rpm 0) that is not one damped mode is flagged ``ringdown_not_single_mode``
    (excluded from identification; :func:`~smartrotor.records.quality.check_ringdown_cross_check`).

    Parameters
    ----------
    ch : dict of ndarray
        Calibrated channels by canonical name (``flap`` [rad]; the drive [V] if mapped).
    fs : float
        Sample rate [Hz].
    row : dict
        The run-sheet row.
    phase_reference : str, optional
        Canonical drive channel whose cut starts the decay.
    labels : dict of str, optional
        File channel name of each canonical channel (for messages).
    pulse : tuple, optional
        The record's 1/rev pulse, if it has one: samples, sample rate [Hz], time of the first
        sample [s] and the file's channel name.

    Returns
    -------
    results : dict
        Frequency, ζ by moving block and by the cross-check, the fit window, the Coulomb fit,
        the measured rpm (with a pulse).
    flags : list of Flag
        Quality findings.
    """
    from smartrotor.signal import harmonics as hm
    from smartrotor.signal.damping import ringdown

    labels = labels or {}
    flags: list[qc.Flag] = []
    rpm = float(row.get("rpm") or 0.0)
    measured = None
    if pulse is not None:
        samples, fs_pulse, t0_pulse, name = pulse
        # a ring-down lasts a few revolutions: their number is judged only at rpm 0
        measured, _, flags = _pulse_check(hm.pulse_edges(samples, fs_pulse, t0_pulse), name,
                                          rpm, 1 if rpm > 0 else qc.DEFAULT_MIN_REVOLUTIONS)
        if any(f.fatal for f in flags):
            return ({"measured_rpm": measured} if measured else {}), flags
    name = reference_drive(ch, phase_reference)
    drive = ch.get(name) if name else None
    r = ringdown(ch["flap"], fs, drive=drive)
    deg = 180.0 / math.pi
    res: dict[str, Any] = {
        "frequency_hz": r.frequency_hz,
        "zeta_moving_block": r.zeta,
        "zeta_cross_check": r.cross_check.zeta if r.cross_check else float("nan"),
        "cross_check_method": "matrix_pencil",
        "cross_check_frequency_hz": r.cross_check.frequency_hz if r.cross_check else float("nan"),
        "zeta_std_bootstrap": r.zeta_std_bootstrap,
        "block_length_s": r.moving_block.block_length_s,
        "block_periods": r.moving_block.block_periods,
        "fit_start_s": r.moving_block.fit_start_s,
        "fit_end_s": r.moving_block.fit_end_s,
        "n_blocks": r.moving_block.n_blocks,
        "zeta_coulomb": r.coulomb.zeta if r.coulomb else float("nan"),
        "friction_amplitude_deg": r.coulomb.friction_amplitude * deg if r.coulomb else float("nan"),
        "noise_deg": r.window.noise * deg,
        "warnings": r.warnings,
    }
    if measured is not None:
        res["measured_rpm"] = measured
    if rpm == 0:
        win = r.window
        first = ch["flap"][win.start:win.start + max(2, int(fs / max(r.frequency_hz, 1e-9)))]
        snr = float(np.max(np.abs(first - win.offset))) / win.noise \
            if first.size and win.noise > 0 else float("inf")
        flags += qc.check_ringdown_cross_check(
            r.zeta, r.cross_check.zeta if r.cross_check else float("nan"),
            r.zeta_std_bootstrap, r.frequency_hz,
            r.cross_check.frequency_hz if r.cross_check else float("nan"), win.frequency_hz,
            snr, labels.get("flap", "flap"))
    return res, flags


def _named(exc: Exception, source: str, where: str = "") -> str:
    """Return the message of ``exc`` with the file (and channel) in front, once."""
    msg = str(exc)
    if source in msg:
        return msg
    return f"{source}: {where + ': ' if where else ''}{msg}"


def _adc_range(cfg: CampaignConfig, record: Record, label: str) -> tuple[float, float] | None:
    rails = cfg.data.get("adc_range", {})
    key = next((k for k in rails if record.has(k) and record.resolve(k) == label), None)
    return tuple(float(v) for v in rails[key]) if key else None  # type: ignore[return-value]


def _calibration_flags(cfg: CampaignConfig, record: Record, raw: dict[str, np.ndarray],
                       units: dict[str, str], labels: dict[str, str]) -> list[qc.Flag]:
    """Monotonic calibrations over the ADC range (else over the samples), in input units."""
    from smartrotor.units import convert

    flags: list[qc.Flag] = []
    for canonical, values in raw.items():
        cal = cfg.calibration.get(canonical)
        if not cal:
            continue
        label = labels[canonical]
        rails = _adc_range(cfg, record, label)
        if rails is None:
            finite = np.asarray(values, dtype=float)
            finite = finite[np.isfinite(finite)]
            if finite.size == 0:
                continue
            rails = (float(finite.min()), float(finite.max()))
        unit, in_unit = units.get(canonical, ""), cal.get("input_unit", "")
        if unit and in_unit:
            try:
                rails = tuple(float(convert(v, unit, in_unit)) for v in rails)
            except InputError:
                continue  # the calibration reports the unit problem
        flags += qc.check_calibration(cal, label, *rails)
    return flags


def _stamp_values(stamp: str) -> list[str]:
    """Return the sizes and times of a :func:`record_stamp`, without the paths.

    The planned stamp and the job's name the same files, but not necessarily by the same path
    string (a job started elsewhere, a cluster node): only what the files are is compared.
    """
    return [entry.rsplit(":", 2)[-1] if entry.endswith(":missing")
            else ":".join(entry.rsplit(":", 2)[-2:]) for entry in stamp.split(";")]


def _unchanged(path: Path, before: str, after: str, planned: str | None) -> None:
    """Refuse a record whose files changed while read, or since the run was planned."""
    if _stamp_values(after) != _stamp_values(before):
        when = "while it was being read"
    elif planned is not None and _stamp_values(before) != _stamp_values(planned):
        when = "after this run planned its jobs"
    else:
        return
    raise RecordError(f"{path}: file_changed: the record file or campaign.yaml changed {when} "
                      "(still being copied or edited?); not analysed: the next run reads it "
                      "again")


def process_run(
    campaign_dir: str | Path,
    run_id: str,
    out_h5: str | Path,
    out_json: str | Path,
    row: dict[str, Any] | None = None,
    planned_stamp: str | None = None,
) -> dict[str, Any]:
    """Process one run: read, check, calibrate, store HDF5, analyse, write the summary JSON.

    A record whose raw file (or ``campaign.yaml``) changes while it is read, or differs from
    ``planned_stamp``, is a failed record (``file_changed``): a file still being copied in must
    not give numbers from part of its data.  The workflow's ``stamp`` param then differs from
    the file's at the next run, which reads it again.

    Parameters
    ----------
    campaign_dir : path
        The campaign folder (``campaign.yaml``, ``runsheet.csv``, records).
    run_id : str
        Run to process.
    out_h5, out_json : path
        Outputs: calibrated record and per-record summary.
    row : dict, optional
        The run-sheet row (typed); read from the run sheet when omitted.
    planned_stamp : str, optional
        :func:`smartrotor.pipeline.campaigns.record_stamp` of the run when the workflow planned
        it (the ingest job's ``stamp`` param); without it only a change during the read counts.

    Returns
    -------
    dict
        The summary written to ``out_json`` (``status`` ``ok`` or ``failed``;
        ``usable_for_identification`` and ``exclusion_reason``; ``unmapped_channels``).
    """
    from smartrotor.errors import InputError

    folder = Path(campaign_dir)
    summary: dict[str, Any] = {"run_id": run_id, "campaign": folder.name, "status": "ok",
                               "error": None, "quality_flags": [], "results": {},
                               "software_version": __version__}
    channels: dict[str, tuple[np.ndarray, str]] = {}
    attrs: dict[str, Any] = {"run_id": run_id, "campaign": folder.name,
                             "software_version": __version__}
    flags: list[qc.Flag] = []
    source = str(folder / RUNSHEET_FILE)
    before = record_stamp(folder, row) if row is not None else None
    try:
        cfg = load_campaign(folder)
        summary["campaign"] = attrs["campaign"] = cfg.name
        attrs["synthetic"] = cfg.synthetic
        if row is None:
            runs = list_runs(folder)
            if run_id not in runs:
                raise ConfigError(f"{folder / RUNSHEET_FILE}: no run {run_id!r}")
            row = runs[run_id]
        summary["row"] = attrs["runsheet_row"] = row
        where = f"{folder / RUNSHEET_FILE} (run {run_id!r})"
        if isinstance(row.get("file"), str):  # a path leaving the campaign, named first
            resolve_record_file(folder, row["file"], where)
        validate_row(row, where)
        path = resolve_record_file(folder, row["file"], where)
        source = str(path)
        if before is None:
            before = record_stamp(folder, row)
        full = read_record(path)
        _unchanged(path, before, record_stamp(folder, row), planned_stamp)
        test = row["test"]
        required = {"flap"}
        if test == "response" and float(row["rpm"]) > 0:
            required.add("once_per_rev")
        _raw, units, labels, f = map_channels(full, cfg, required)
        pulse_label = None
        if test == "ringdown":  # a ring-down needs only the flap (the drive, 1/rev if mapped)
            keep = {"flap", *DRIVES}
            f = [x for x in f if x.code != "missing_channel" or x.channel in required
                 or cfg.channel_map.get(x.channel) in keep]
            pulse_label = labels.get("once_per_rev")
            labels = {k: v for k, v in labels.items() if k in keep}
            units = {k: v for k, v in units.items() if k in keep}
        flags += f
        summary["unmapped_channels"] = attrs["unmapped_channels"] = \
            unmapped_channels(full, labels)
        flags += qc.check_notes(full.notes)
        _fatal(full, flags)
        try:
            record = full.select(list(labels.values()), resample=cfg.resample)
        except RecordError as exc:
            code = exc.code or "mixed_rates"
            flags.append(qc.Flag(code, "*", str(exc).split(": ", 1)[-1], True))
            raise
        inv = {v: k for k, v in labels.items()}
        raw = {inv[k]: v for k, v in record.channels.items()}
        flap_key = labels.get("flap")
        pulse = None
        if test == "ringdown" and pulse_label is not None:
            # the 1/rev pulse of a ring-down, read on its own (its rate, length and state are
            # its own; a stopped rotor's constant line is no fault): only its edges are used
            try:
                alone = full.select([pulse_label])
                pulse = (alone.channels[alone.resolve(pulse_label)], alone.sample_rate_hz,
                         alone.t0_s, pulse_label)
            except (RecordError, KeyError):
                pulse = None
        if test == "ringdown" and flap_key and "resampled" in record.info[flap_key].time_source:
            flags.append(qc.Flag("mixed_rates", flap_key,
                                 f"the flap channel {flap_key!r} of a ring-down would be "
                                 "resampled (band-limited noise biases the damping); map a "
                                 "drive channel of the flap's rate", True))
        attrs.update(raw_file=str(row["file"]), raw_sha256=record.sha256,
                     sample_rate_hz=record.sample_rate_hz, t0_s=record.t0_s)
        summary.update(raw_file=str(row["file"]), raw_sha256=record.sha256,
                       sample_rate_hz=record.sample_rate_hz)
        rate_hz, rate_source = cfg.expected_rate(row)
        flags += qc.check_lengths(record.channels)
        flags += qc.check_sample_rate(record.sample_rate_hz, rate_hz, rate_source)
        flags += qc.check_timing(record.info, rate_hz)
        flags += qc.check_nonfinite(raw, required, labels)
        for canonical, values in raw.items():
            rails = _adc_range(cfg, full, labels[canonical])
            # the glitch test's percentiles describe a steady record's signals; not a pulse
            # train (pulses may be rarer), nor a ring-down (its signal may be brief)
            steady = test == "response" and canonical != "once_per_rev"
            flags += qc.check_range(values, labels[canonical], rails, glitches=steady)
            if canonical != "once_per_rev":   # a pulse is flat-topped by nature: only its
                flags += qc.check_clipping(values, labels[canonical], rails)   # edges are used
        flags += _calibration_flags(cfg, full, raw, units, labels)
        _fatal(record, flags)
        try:
            calibrated = calibrate(raw, units, cfg.calibration)
        except SmartrotorError as exc:
            raise RecordError(_named(exc, source)) from exc
        channels = {k: (c.data, c.unit) for k, c in calibrated.items()}
        data = {k: c.data for k, c in calibrated.items()}
        if "flap" in data:
            flags += qc.check_flap_angle(data["flap"], labels.get("flap", "flap"))
        flags += qc.check_loads(data, labels)
        _fatal(record, flags)
        min_revs = int(cfg.data.get("min_revolutions", qc.DEFAULT_MIN_REVOLUTIONS))
        try:
            if test == "response":
                res, f = analyse_response(data, record.sample_rate_hz, record.t0_s, row,
                                          min_revs, labels, cfg.phase_reference)
            else:
                res, f = analyse_ringdown(data, record.sample_rate_hz, row, cfg.phase_reference,
                                          labels=labels, pulse=pulse)
        except InputError as exc:
            chan = labels.get("flap", "flap")
            raise RecordError(_named(exc, source, f"channel {chan!r} ({test})")) from exc
        flags += f
        _fatal(record, flags)
        summary["results"] = res
    except SmartrotorError as exc:
        summary["status"] = "failed"
        summary["error"] = _named(exc, source)
    except Exception as exc:  # a bug must not stop the other records either; it is reported
        summary["status"] = "failed"
        summary["error"] = f"{source}: internal error ({type(exc).__name__}): {exc}"
    summary["quality_flags"] = [fl.as_dict() for fl in flags]
    usable, reason = qc.identification_use(summary["status"], flags)
    summary["usable_for_identification"] = usable
    summary["exclusion_reason"] = reason
    attrs.update(status=summary["status"], error=summary["error"] or "",
                 quality_flags=summary["quality_flags"], usable_for_identification=usable,
                 exclusion_reason=reason)
    write_record_h5(out_h5, channels if summary["status"] == "ok" else {}, attrs)
    write_json(out_json, summary)
    return summary


TEST_POINT_COLUMNS = list(RUNSHEET_COLUMNS) + [
    "status", "usable_for_identification", "exclusion_reason", "measured_rpm", "n_revolutions",
    "drive_frequency_hz", "analysis_frequency_hz",
    "flap_amplitude_deg", "flap_phase_deg", "flap_mean_deg", "flap_phase_pulse_deg",
    "excitation_harmonic", "drive_amplitude_V",
    "thrust_amplitude_N", "thrust_phase_deg", "thrust_mean_N",
    "flap_moment_amplitude_Nm", "flap_moment_phase_deg", "flap_moment_mean_Nm",
    "torque_amplitude_Nm", "torque_phase_deg", "torque_mean_Nm",
    # noise floor of the harmonic estimates (1 sigma, smartrotor.signal.noise; issue #15)
    "flap_amplitude_std_deg", "flap_phase_std_deg", "thrust_amplitude_std_N",
    "thrust_phase_std_deg", "flap_moment_amplitude_std_Nm", "flap_moment_phase_std_deg",
    "torque_amplitude_std_Nm", "torque_phase_std_deg",
    "quality_flags", "error",
]
RINGDOWN_COLUMNS = list(RUNSHEET_COLUMNS) + [
    "status", "usable_for_identification", "exclusion_reason", "measured_rpm", "frequency_hz",
    "zeta_moving_block", "zeta_cross_check", "cross_check_method",
    "cross_check_frequency_hz", "zeta_std_bootstrap", "zeta_group_mean", "zeta_group_std",
    "n_group", "block_length_s", "block_periods", "fit_start_s", "fit_end_s", "n_blocks",
    "zeta_coulomb", "friction_amplitude_deg", "noise_deg", "quality_flags", "error",
]


def _read_summary(path: Path) -> dict[str, Any] | str:
    """Read a record's summary JSON; return why it cannot be used instead (naming the file).

    A truncated file, or one from another layout (no ``status``, flags that are not a list of
    ``{"code": ...}``), was a JSONDecodeError / KeyError traceback of the campaign's job.
    """
    try:
        summary = json.loads(path.read_text(encoding="utf8"))
    except (OSError, ValueError) as exc:
        return f"{path}: unreadable processed summary ({exc}); delete it and run again"
    flags = summary.get("quality_flags", []) if isinstance(summary, dict) else None
    if not (isinstance(summary, dict) and summary.get("status") in ("ok", "failed")
            and isinstance(summary.get("results", {}), dict) and isinstance(flags, list)
            and all(isinstance(f, dict) and "code" in f for f in flags)):
        return (f"{path}: not a record summary of this layout (no status, results or quality "
                "flags as this version writes them); delete it and run again")
    return summary


def aggregate_campaign(
    campaign_dir: str | Path, records_dir: str | Path, out_test_points: str | Path,
    out_ringdowns: str | Path,
) -> tuple[int, int]:
    """Write ``test_points.csv`` and ``ringdowns.csv`` from the per-record summaries.

    Every run-sheet row gets a row (response → test points, ringdown → ring-downs): failed or
    missing records appear with ``status`` and ``error`` so nothing vanishes silently.  A row
    whose record has the content (raw SHA-256) of an earlier row's -- a hard link or a copy of
    its file under another run id -- is a failed row (``duplicate_record``): one record never
    stands for two test points.  Repeated
    ring-downs (same series, rpm, excitation, voltage, bias, collective, bearing) get the
    group's mean and sample standard deviation of ζ — the uncertainty to quote.

    Parameters
    ----------
    campaign_dir : path
        The campaign folder (its run sheet).
    records_dir : path
        Folder of the per-record summaries ``<run_id>.json``.
    out_test_points, out_ringdowns : path
        The two tables to write.

    Returns
    -------
    tuple of int
        Numbers of test-point and ring-down rows.
    """
    from smartrotor.signal.damping import zeta_scatter

    folder = Path(campaign_dir)
    lines = read_runsheet_lines(folder / RUNSHEET_FILE) \
        if (folder / RUNSHEET_FILE).is_file() else []
    repeated = {i: (key, message) for i, key, message in repeated_rows(lines, folder)}
    tp, rd = [], []
    shas: dict[str, tuple[int, str]] = {}     # raw SHA-256 -> (line, run id) of its first row
    for i, row in lines:
        run_id = str(row.get("run_id") or "")
        out = {c: row.get(c) for c in RUNSHEET_COLUMNS}
        codes: list[str] = []
        summary = None
        bad = None
        if i in repeated:   # a later row of a run id or record file: never another's numbers
            key, message = repeated[i]
            bad = (f"duplicate_{key}", message)
        elif not run_id:
            bad = ("bad_run_id", "run_id is empty")
        elif (why := name_problem(run_id)) is not None:
            shown = run_id if len(run_id) <= 40 else run_id[:40] + "..."
            bad = ("bad_run_id", f"run_id {shown!r} is not usable: {why}")
        if bad is not None:
            out["status"] = "failed"
            out["error"] = f"{folder / RUNSHEET_FILE} line {i}: {bad[1]}"
            out["usable_for_identification"] = False
            out["exclusion_reason"] = bad[0]
            codes.append(bad[0])
        else:
            path = Path(records_dir) / f"{run_id}.json"
            summary = _read_summary(path) if path.is_file() else None
            if isinstance(summary, str):    # unreadable, or of another layout: a failed row
                out["status"] = "failed"
                out["error"] = summary
                out["usable_for_identification"] = False
                out["exclusion_reason"] = "unreadable_summary"
                codes.append("unreadable_summary")
            elif summary is not None and (first := shas.get(summary.get("raw_sha256"))):
                # a hard link or a copy of an earlier row's file: one record, not two points
                out["status"] = "failed"
                out["error"] = (f"{folder / RUNSHEET_FILE} line {i}: record file "
                                f"{row.get('file')!r} has the same content (SHA-256) as the "
                                f"record of run {first[1]!r} (line {first[0]}): one record per "
                                "row")
                out["usable_for_identification"] = False
                out["exclusion_reason"] = "duplicate_record"
                codes.append("duplicate_record")
            elif summary is not None:
                if summary.get("raw_sha256"):
                    shas.setdefault(summary["raw_sha256"], (i, run_id))
                out["status"] = summary["status"]
                out["error"] = summary.get("error")
                out["usable_for_identification"] = summary.get(
                    "usable_for_identification", summary["status"] == "ok")
                out["exclusion_reason"] = summary.get("exclusion_reason", "")
                out.update(summary.get("results", {}))
                codes += [f["code"] for f in summary.get("quality_flags", [])]
            else:
                out["status"] = "missing"
                out["error"] = f"no processed summary for run {run_id!r}"
                out["usable_for_identification"] = False
                out["exclusion_reason"] = "status missing"
        out["quality_flags"] = ";".join(dict.fromkeys(codes))
        (rd if row.get("test") == "ringdown" else tp).append(out)
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in rd:
        key = tuple(csv_cell(r.get(k)) for k in ("series", "rpm", "excitation_hz", "voltage_rms",
                                               "ac_bias", "collective_deg", "bearing"))
        groups.setdefault(key, []).append(r)
    for members in groups.values():
        ok = [m["zeta_moving_block"] for m in members if m.get("status") == "ok"
              and m.get("zeta_moving_block") is not None]
        mean, std, n = zeta_scatter(np.asarray(ok, dtype=float))
        for m in members:
            m.update(zeta_group_mean=mean, zeta_group_std=std, n_group=n)
    write_csv(Path(out_test_points), TEST_POINT_COLUMNS, tp)
    write_csv(Path(out_ringdowns), RINGDOWN_COLUMNS, rd)
    return len(tp), len(rd)


__all__ = ["aggregate_campaign", "analyse_response", "analyse_ringdown",
           "map_channels", "process_run"]
