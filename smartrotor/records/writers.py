"""Writers of test records in the three supported formats (for tests, examples and the virtual rig).

They write what LabVIEW (TDMS, LVM) or a spreadsheet (CSV) would: the readers in this package
read them back, and so do npTDMS and lvm-read on their own.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np


def write_tdms(
    path: str | Path,
    channels: Mapping[str, np.ndarray],
    sample_rate_hz: float,
    units: Mapping[str, str] | None = None,
    group: str = "Rotor",
) -> None:
    """Write channels to a TDMS file, one group, ``wf_increment`` = 1/``sample_rate_hz`` [s].

    A channel name ``g/c`` is written as channel ``c`` of group ``g``.
    """
    from nptdms import ChannelObject, TdmsWriter

    units = units or {}
    objs = []
    for name, data in channels.items():
        grp, ch = name.split("/", 1) if "/" in name else (group, name)
        props = {
            "wf_increment": 1.0 / sample_rate_hz,
            "wf_start_offset": 0.0,
            "wf_samples": len(data),
            "unit_string": units.get(name, ""),
            "NI_ChannelName": ch,
        }
        objs.append(ChannelObject(grp, ch, np.asarray(data, dtype=np.float64), properties=props))
    with TdmsWriter(str(path)) as writer:
        writer.write_segment(objs)


def write_lvm(
    path: str | Path,
    channels: Mapping[str, np.ndarray],
    sample_rate_hz: float,
    units: Mapping[str, str] | None = None,
    decimals: int = 6,
) -> None:
    """Write channels to a one-segment LVM file (Tab separated, X_Columns=One)."""
    units = units or {}
    names = list(channels)
    n = len(next(iter(channels.values())))
    dt = 1.0 / sample_rate_hz
    tab = "\t"
    head = [
        "LabVIEW Measurement\t",
        "Writer_Version\t2",
        "Reader_Version\t2",
        "Separator\tTab",
        "Decimal_Separator\t.",
        "Multi_Headings\tNo",
        "X_Columns\tOne",
        "Time_Pref\tRelative",
        "Operator\tsmartrotor",
        "Date\t2000/01/01",
        "Time\t00:00:00",
        "***End_of_Header***\t",
        "\t",
        f"Channels\t{len(names)}\t",
        "Samples\t" + tab.join(str(n) for _ in names) + tab,
        "Date\t" + tab.join("2000/01/01" for _ in names) + tab,
        "Time\t" + tab.join("00:00:00" for _ in names) + tab,
        "Y_Unit_Label\t" + tab.join(units.get(k, "") for k in names) + tab,
        "X_Dimension\t" + tab.join("Time" for _ in names) + tab,
        "X0\t" + tab.join("0.0000000000000000E+0" for _ in names) + tab,
        "Delta_X\t" + tab.join(repr(dt) for _ in names) + tab,
        "***End_of_Header***\t",
        "X_Value\t" + tab.join(names) + "\tComment",
    ]
    table = np.column_stack([np.arange(n) * dt] + [np.asarray(channels[k]) for k in names])
    with open(path, "w", encoding="utf8", newline="\n") as handle:
        handle.write("\n".join(head) + "\n")
        np.savetxt(handle, table, delimiter="\t",
                   fmt=["%.10g"] + [f"%.{decimals}g"] * len(names))


def write_csv(
    path: str | Path,
    channels: Mapping[str, np.ndarray],
    sample_rate_hz: float,
    units: Mapping[str, str] | None = None,
    decimals: int = 6,
) -> None:
    """Write channels to a CSV file with a ``time [s]`` column and ``name [unit]`` headers."""
    units = units or {}
    names = list(channels)
    n = len(next(iter(channels.values())))
    t = np.arange(n) / sample_rate_hz
    header = ["time [s]"] + [f"{k} [{units[k]}]" if units.get(k) else k for k in names]
    table = np.column_stack([t] + [np.asarray(channels[k]) for k in names])
    np.savetxt(path, table, delimiter=",", fmt=["%.10g"] + [f"%.{decimals}g"] * len(names),
               header=",".join(header), comments="")
