"""``smartrotor harmonics FILE --channel NAME --pulse-channel NAME``: n/rev content of a record."""

from __future__ import annotations

import argparse
from typing import Any

from smartrotor.cli._common import add_json_flag, finite_float, path_text


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``harmonics`` subcommand."""
    parser = subparsers.add_parser(
        "harmonics",
        help="rotor speed and n/rev amplitudes/phases of a channel",
        description="Rotor speed from the 1/rev pulse and the amplitude (half peak-to-peak) and "
        "phase (relative to the 1/rev pulse, y = A cos(n psi + phi)) of harmonics n = 1..N over "
        "whole revolutions, in the channel's raw unit.",
    )
    parser.add_argument("file", type=path_text, help="record file (.tdms, .lvm, .csv)")
    parser.add_argument("--channel", required=True, help="channel to analyse")
    parser.add_argument("--pulse-channel", required=True, help="1/rev pulse channel")
    parser.add_argument("--n-max", type=int, default=10, help="highest harmonic (default 10)")
    parser.add_argument("--frequency-hz", type=finite_float, default=None,
                        help="also report the tone at this frequency (need not be a harmonic)")
    add_json_flag(parser)
    return parser


#: fewest whole revolutions for harmonics (one revolution gives no check of the speed)
MIN_REVOLUTIONS = 2


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Analyse the record; return rpm and harmonics [{n, amplitude, phase_deg}].

    Raises
    ------
    RecordError
        Naming the file and channel, if the two channels are at different rates, the record
        holds fewer than two whole revolutions, a revolution has too few samples for the n/rev
        asked (``2·n_max + 1``), or a tone is asked beyond what the record resolves.
    """
    import numpy as np

    from smartrotor.errors import InputError, RecordError
    from smartrotor.records.registry import read_record
    from smartrotor.signal import harmonics as hm

    if args.n_max < 1:
        raise InputError(f"--n-max must be >= 1, got {args.n_max}")
    full = read_record(args.file)
    name, pulse_name = full.resolve(args.channel), full.resolve(args.pulse_channel)
    rec = full.select([name, pulse_name])
    fs = rec.sample_rate_hz
    y = rec.channels[name]
    edges = hm.pulse_edges(rec.channels[pulse_name], fs, rec.t0_s)
    if edges.size < 2:
        raise RecordError(f"{args.file}: channel {pulse_name!r}: no 1/rev pulse train found")
    if edges.size - 1 < MIN_REVOLUTIONS:
        raise RecordError(f"{args.file}: channel {pulse_name!r}: {edges.size - 1} whole "
                          f"revolution(s) in {y.size} samples; harmonics need at least "
                          f"{MIN_REVOLUTIONS}")
    per_rev = float(np.median(np.diff(edges))) * fs
    if per_rev < 2 * args.n_max + 1:
        raise RecordError(f"{args.file}: channel {name!r}: {per_rev:.3g} samples per "
                          f"revolution cannot resolve harmonics up to {args.n_max}/rev (need "
                          f"{2 * args.n_max + 1}); lower --n-max or sample faster")
    try:
        h = hm.nrev_harmonics(y, fs, edges, args.n_max, t0_s=rec.t0_s)
    except InputError as exc:
        raise RecordError(f"{args.file}: channel {name!r}: {exc}") from exc
    out: dict[str, Any] = {
        "file": args.file,
        "channel": name,
        "unit": rec.unit(name),
        "sample_rate_hz": fs,
        "rpm": h.rpm,
        "n_revolutions": h.n_revolutions,
        "mean": h.mean,
        "harmonics": [{"n": int(n), "amplitude": float(a), "phase_deg": float(p)}
                      for n, a, p in zip(h.n, h.amplitude, h.phase_deg, strict=True)],
    }
    if args.frequency_hz is not None:
        if not 0 < args.frequency_hz < 0.5 * fs:
            raise RecordError(f"{args.file}: --frequency-hz {args.frequency_hz:g} outside "
                              f"(0, {0.5 * fs:g}) Hz (the Nyquist frequency of {fs:g} Hz)")
        try:
            t = hm.tone(y, fs, args.frequency_hz, edges, args.n_max, t0_s=rec.t0_s)
        except InputError as exc:
            raise RecordError(f"{args.file}: channel {name!r}: {exc}") from exc
        out["tone"] = {"frequency_hz": t.frequency_hz, "amplitude": t.amplitude,
                       "phase_deg": t.phase_deg}
    return out
