"""Write a campaign folder whose records come from the virtual rig (the model as the test).

The physical signals of :mod:`smartrotor.rig.signals` go through the sensor model of
:mod:`smartrotor.rig.sensors` (inverse calibrations and white noise) into TDMS, LVM and CSV
files with a run sheet, in the layout of ``data/raw/README.md``.  Ingesting such a campaign and
comparing its ``test_points.csv`` with its ``predictions.csv`` closes the loop between the
measurement side and the model: they must agree to the noise and the analysis error.  The
campaign is labelled ``synthetic: true``; its records are not measurements.  Both facilities of
the paper are covered: the hover stand (Froude rotor: one drive channel, rotating balance) and the
vacuum chamber (Mach rotor: the two ac-bias sheet voltages, no aerodynamic loads, thrust bearing
per run).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from smartrotor.config import Rotor, load_rotor
from smartrotor.errors import InputError
from smartrotor.rig.sensors import (
    DRIVE_GAIN,
    RUNSHEET_HEADER,
    campaign_yaml,
    hall_voltage,
    pulse_train,
    sensor_channels,
    write_record,
)
from smartrotor.rig.signals import response_signals, ringdown_signals

RIG_HEADER = """\
# SYNTHETIC CAMPAIGN FROM THE VIRTUAL RIG -- records computed by smartrotor.rig.signals (the coupled
# model: FET periodic solution with hinge friction, hub loads by force summation, bench
# ring-downs by matrix exponential) through the sensor model of smartrotor.rig.sensors.
# NOT measurements: the model is the test. Regenerate with {script}."""

#: the two facilities of the paper: environment of the model, drive channels, hub balance
FACILITIES = {
    "hover_stand": {"environment": "hover", "drive": "single", "balance": True,
                    "label": "on the hover stand"},
    "vacuum_chamber": {"environment": "vacuum", "drive": "ac_bias", "balance": False,
                       "label": "in the vacuum chamber"},
}


def _csv_text(value: Any) -> str:
    text = str(value)
    return f'"{text.replace(chr(34), chr(34) * 2)}"' if any(c in text for c in ',"\n') else text


def _bool(value: Any) -> str:
    return "true" if value else "false"


def make_rig_campaign(folder: str | Path, rotor: Rotor | str, responses: list[Mapping[str, Any]],
                      ringdowns: list[Mapping[str, Any]], fs: float = 1000.0,
                      duration: float = 2.0, seed: int = 1, noise: float = 0.005,
                      facility: str = "hover_stand", rotor_name: str | None = None,
                      script: str = "workflow/scripts/make_rig_campaign.py",
                      description: str | None = None) -> None:
    """Write ``campaign.yaml``, ``runsheet.csv`` and the records of a rig campaign.

    Parameters
    ----------
    folder : path
        Campaign folder to create.
    rotor : Rotor or str
        The rig's rotor.
    responses : list of mapping
        ``run_id``, ``file`` (extension sets the format), ``series``, ``rpm`` [rpm],
        ``excitation_hz`` [Hz], ``voltage_rms`` [V], optional ``collective_deg`` [deg],
        ``ac_bias`` [-] (default 1), ``bearing`` (default: the rotor's), ``notes``.
    ringdowns : list of mapping
        ``run_id``, ``file``, ``series``, ``voltage_rms`` [V], ``t_cut`` [s], optional
        ``duration`` [s], ``fs`` [Hz] (default the campaign's), ``notes``: bench ring-downs at
        0 rpm; with ``rpm`` [rpm] > 0 (and optional ``bearing``) ring-downs with the hinge
        loaded, marched with exact stick-slip (:func:`smartrotor.rig.signals.ringdown_signals`);
        ``pulse: true`` adds the 1/rev pulse channel (its own noise stream: the other channels
        are those of the record without it).
    fs, duration : float
        Sample rate [Hz] and record length [s] of the responses.
    seed : int
        Noise seed (the campaign is deterministic).
    noise : float
        Hall-channel noise, fraction of the channel's peak-to-peak.
    facility : {"hover_stand", "vacuum_chamber"}
        Environment of the model (hover / vacuum), the drive channels (one sine ``Drive`` /
        the ac-bias pair ``S1``, ``S2``) and whether a rotating balance records hub loads
        (:data:`FACILITIES`).
    rotor_name : str, optional
        What ``campaign.yaml`` names as the rotor (default: the Rotor's name, ``froude`` or
        ``mach``).
    script : str
        The generator named in the file header.
    description : str, optional
        Campaign description (default: counts of records).

    Raises
    ------
    InputError
        For an unknown facility, or a condition the rig cannot produce (the message names the
        run).
    """
    if facility not in FACILITIES:
        raise InputError(f"facility must be one of {', '.join(FACILITIES)} (got {facility!r})")
    fac = FACILITIES[facility]
    rot = load_rotor(rotor)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    n_loaded = sum(1 for r in ringdowns if float(r.get("rpm", 0.0)) > 0)
    loaded_text = f" and {n_loaded} with the hinge loaded (rpm > 0)" if n_loaded else ""
    text = description or (f"Virtual-rig campaign of the {rot.name} rotor {fac['label']}: "
                           f"{len(responses)} response records, {len(ringdowns) - n_loaded} "
                           f"bench ring-downs{loaded_text}.")
    (folder / "campaign.yaml").write_text(
        campaign_yaml(folder.name, fs if all(float(r.get("fs", fs)) == fs for r in ringdowns)
                      else None, seed, header=RIG_HEADER.format(script=script),
                      description="  " + text, generator=f"smartrotor.rig.campaign (seed {seed})",
                      facility=facility, rotor=rotor_name or rot.name.lower(),
                      drive=fac["drive"], balance=fac["balance"]),
        encoding="utf8")
    lines = [RUNSHEET_HEADER]
    t = np.arange(int(round(duration * fs))) / fs
    for r in responses:
        coll = float(r.get("collective_deg", 0.0))
        bias = float(r.get("ac_bias", 1.0))
        bearing = r.get("bearing", rot.friction.bearing_installed)
        try:
            s = response_signals(rot, t, rpm=float(r["rpm"]),
                                 excitation_hz=float(r["excitation_hz"]),
                                 voltage_rms=float(r["voltage_rms"]), ac_bias=bias,
                                 collective_deg=coll, environment=fac["environment"],
                                 bearing=bool(bearing))
        except InputError as exc:
            raise InputError(f"rig run {r['run_id']!r}: {exc}") from exc
        loads = np.vstack([s.thrust_N, s.flap_moment_Nm, s.torque_Nm]) if fac["balance"] \
            else None
        ch = sensor_channels(t, s.flap_deg, s.drive_s1_V, loads, float(r["rpm"]), rng, noise,
                             drive2_v=s.drive_s2_V if fac["drive"] == "ac_bias" else None)
        write_record(folder / r["file"], ch, fs)
        lines.append(f"{r['run_id']},{r['file']},response,{r['series']},{float(r['rpm']):g},"
                     f"{float(r['excitation_hz']):g},{float(r['voltage_rms']):g},{bias:g},"
                     f"{coll:g},{_bool(bearing)},{_csv_text(r.get('notes', 'virtual rig'))}\n")
    for r in ringdowns:
        rate = float(r.get("fs", fs))
        tr = np.arange(int(round(float(r.get("duration", 0.8)) * rate))) / rate
        rpm = float(r.get("rpm", 0.0))
        bearing = r.get("bearing")
        try:
            rd = ringdown_signals(rot, tr, voltage_rms=float(r["voltage_rms"]),
                                  t_cut=float(r["t_cut"]), rpm=rpm,
                                  environment=fac["environment"],
                                  bearing=None if bearing is None else bool(bearing))
        except InputError as exc:
            raise InputError(f"rig run {r['run_id']!r}: {exc}") from exc
        hall = hall_voltage(rd.flap_deg)
        ch = {"Hall": hall + noise * np.ptp(hall) * rng.standard_normal(tr.size)}
        drive = rd.drive_s1_V / DRIVE_GAIN + 0.002 * rng.standard_normal(tr.size)
        if fac["drive"] == "ac_bias":   # the bench drive is a pure sine: S1 = S2
            ch.update(S1=drive, S2=drive.copy())
        else:
            ch["Drive"] = drive
        if r.get("pulse") and rpm > 0:
            pulse_rng = np.random.default_rng([seed, len(lines)])
            ch["OncePerRev"] = pulse_train(tr, rpm, pulse_rng) \
                + 0.01 * pulse_rng.standard_normal(tr.size)
        write_record(folder / r["file"], ch, rate)
        loaded = (f"; hinge loaded: mu {rd.mu:g} friction moment {rd.friction_moment_Nm:.4g} N m"
                  if rd.friction_moment_Nm > 0 else "")
        fitted = rot.friction.bearing_installed if bearing is None else bool(bearing)
        note = r.get("notes") or (f"virtual rig: {'flap' if rpm > 0 else 'bench'} mode zeta "
                                  f"{rd.zeta:.4f} at {rd.frequency_hz:.4f} Hz{loaded}")
        lines.append(f"{r['run_id']},{r['file']},ringdown,{r['series']},{rpm:g},"
                     f"{rd.frequency_hz:.6g},{float(r['voltage_rms']):g},1,0,"
                     f"{_bool(fitted)},{_csv_text(note)}\n")
    (folder / "runsheet.csv").write_text("".join(lines), encoding="utf8")
