"""``smartrotor damping FILE --channel NAME``: ζ and damped frequency of a ring-down record."""

from __future__ import annotations

import argparse
from typing import Any

from smartrotor.cli._common import add_json_flag, path_text


def register(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``damping`` subcommand."""
    parser = subparsers.add_parser(
        "damping",
        help="damping ratio of a free decay (moving block + matrix-pencil cross-check)",
        description="Find the free decay in a raw TDMS/LVM/CSV record and estimate the damping "
        "ratio by the moving-block method, cross-checked by a matrix pencil; also the "
        "viscous+Coulomb envelope fit. Values in the channel's raw unit.",
    )
    parser.add_argument("file", type=path_text, help="record file (.tdms, .lvm, .csv)")
    parser.add_argument("--channel", required=True, help="response channel (TDMS group/channel "
                        "or a unique bare name)")
    parser.add_argument("--drive-channel", default=None,
                        help="drive channel: the decay starts after the drive is cut")
    add_json_flag(parser)
    return parser


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Analyse the record; return zeta, frequency_hz, method, block_length_s, cross_check.

    Raises
    ------
    RecordError
        Naming the file and channel, if the channels are at different rates or the record holds
        no free decay long enough for the analysis (too few samples, periods or crossings).
    """
    from smartrotor.errors import InputError, RecordError
    from smartrotor.records.registry import read_record
    from smartrotor.signal.damping import ringdown

    full = read_record(args.file)
    name = full.resolve(args.channel)
    drive_name = full.resolve(args.drive_channel) if args.drive_channel else None
    rec = full.select([name] + ([drive_name] if drive_name else []))
    drive = rec.channels[drive_name] if drive_name else None
    try:
        r = ringdown(rec.channels[name], rec.sample_rate_hz, drive=drive)
    except InputError as exc:
        raise RecordError(f"{args.file}: channel {name!r} ({rec.channels[name].size} samples "
                          f"at {rec.sample_rate_hz:g} Hz): {exc}") from exc
    mb = r.moving_block
    out: dict[str, Any] = {
        "file": args.file,
        "channel": name,
        "sample_rate_hz": rec.sample_rate_hz,
        "zeta": r.zeta,
        "frequency_hz": r.frequency_hz,
        "method": "moving_block",
        "block_length_s": mb.block_length_s,
        "fit_window_s": [mb.fit_start_s, mb.fit_end_s + mb.block_length_s],
        "n_blocks": mb.n_blocks,
        "zeta_std_bootstrap": r.zeta_std_bootstrap,
        "cross_check": {"method": "matrix_pencil",
                        "zeta": r.cross_check.zeta if r.cross_check else None,
                        "frequency_hz": r.cross_check.frequency_hz if r.cross_check else None},
    }
    if r.coulomb is not None:
        out["coulomb"] = {"zeta": r.coulomb.zeta,
                          "friction_amplitude": r.coulomb.friction_amplitude,
                          "unit": rec.unit(name)}
    return out
