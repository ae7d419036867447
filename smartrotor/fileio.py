"""Files: atomic output, JSON, CSV tables and content hashes.

Every output of smartrotor is written through :func:`atomic_write`: to a temporary file in the
same folder, then renamed, so a reader (or a Snakemake job killed half-way) never sees a partially
written file.  JSON is written with :func:`write_json` (numpy values made plain, NaN as null);
tables with :func:`write_csv` and read back with :func:`read_csv`.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

#: byte-order marks of UTF-16 text (little and big endian)
UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")


def decode_text(raw: bytes) -> tuple[str, str]:
    """Decode the bytes of a lab or spreadsheet text file: ``(text, encoding)``.

    UTF-16 when the bytes start with its byte-order mark, UTF-8 (a byte-order mark is dropped)
    when the bytes are valid UTF-8, else Windows-1252 (bytes it leaves undefined become U+FFFD).
    """
    if raw.startswith(UTF16_BOMS):
        try:
            return raw.decode("utf-16"), "utf-16"
        except UnicodeDecodeError:
            pass
    try:
        return raw.decode("utf-8-sig"), "utf-8"
    except UnicodeDecodeError:
        return raw.decode("cp1252", errors="replace"), "cp1252"


def atomic_write(path: str | os.PathLike[str], writer: Callable[[Path], None]) -> Path:
    """Call ``writer(tmp_path)`` and move the result to ``path`` atomically.

    Parameters
    ----------
    path : path-like
        Final file name; its folder is created if needed.
    writer : callable
        Writes the complete file to the temporary path it is given.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{final.name}.", suffix=".tmp", dir=final.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        writer(tmp_path)
        os.chmod(tmp_path, 0o666 & ~_umask())
        os.replace(tmp_path, final)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise
    return final


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def to_plain(obj: Any) -> Any:
    """Convert numpy scalars/arrays and complex numbers into JSON-serialisable values.

    Non-finite floats become None (JSON null); complex numbers ``[re, im]``; mappings get string
    keys.
    """
    if isinstance(obj, Mapping):
        return {str(k): to_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_plain(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return value if math.isfinite(value) else None
    if isinstance(obj, complex):
        return [obj.real, obj.imag]
    return obj


def write_json(path: str | os.PathLike[str], data: Any, indent: int | None = 1) -> Path:
    """Write ``data`` as JSON (UTF-8, :func:`to_plain` first) to ``path`` atomically."""
    text = json.dumps(to_plain(data), indent=indent, sort_keys=False)
    return atomic_write_text(path, text + "\n")


def sha256_of(path: str | os.PathLike[str], chunk: int = 1 << 20) -> str:
    """Return the SHA-256 hex digest of a file's bytes (read in chunks, never modified)."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(chunk), b""):
            digest.update(block)
    return digest.hexdigest()


def csv_cell(value: Any) -> str:
    """Text of one CSV cell: '' for None and non-finite floats, true/false, %.10g for floats."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.10g}"
    return str(value)


def finite_number(value: Any) -> float | None:
    """``value`` as a finite float; None if missing, blank, boolean, not a number or not finite.

    Parameters
    ----------
    value : Any
        A cell (text) or a number.
    """
    if value is None or isinstance(value, bool) or (isinstance(value, str) and not value.strip()):
        return None
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if math.isfinite(out) else None


def csv_number(row: Mapping[str, Any], key: str) -> float | None:
    """``row[key]`` as a finite float, or None if missing, blank, not a number or not finite."""
    return finite_number(row.get(key))


def read_csv(path: str | os.PathLike[str]) -> list[dict[str, str]]:
    """Rows of a CSV file with a header line (empty list if the file does not exist)."""
    path = Path(path)
    if not path.exists():
        return []
    with open(path, newline="", encoding="utf8") as handle:
        return list(csv.DictReader(handle))


def write_csv(path: str | os.PathLike[str], columns: Sequence[str],
              rows: Iterable[Mapping[str, Any]]) -> Path:
    """Write ``rows`` (mappings; missing keys give empty cells) under ``columns``, atomically."""
    rows = list(rows)

    def _w(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(columns)
            for r in rows:
                writer.writerow([csv_cell(r.get(c)) for c in columns])

    return atomic_write(path, _w)
