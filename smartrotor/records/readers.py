"""Dispatch to the reader of a record file by its extension."""

from __future__ import annotations

from pathlib import Path

from smartrotor.errors import RecordError
from smartrotor.records.record import Record

SUFFIXES = (".tdms", ".lvm", ".csv")


def read_record(path: str | Path) -> Record:
    """Read a TDMS, LVM or CSV record (chosen by the file extension).

    Raises
    ------
    RecordError
        If the file does not exist or has an unknown extension, or its reader fails.
    """
    path = Path(path)
    if not path.is_file():
        raise RecordError(f"{path}: record file not found")
    suffix = path.suffix.lower()
    if suffix == ".tdms":
        from smartrotor.records.tdms import read_tdms

        return read_tdms(path)
    if suffix == ".lvm":
        from smartrotor.records.lvm import read_lvm

        return read_lvm(path)
    if suffix == ".csv":
        from smartrotor.records.csv import read_csv

        return read_csv(path)
    raise RecordError(f"{path}: unknown record format {suffix!r} (expected {', '.join(SUFFIXES)})")
