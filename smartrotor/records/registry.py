"""The registry of record file formats, and :func:`read_record`, which dispatches by suffix.

A format is one module in :mod:`smartrotor.records.formats` that calls :func:`register_format`
at import time with its name, file suffixes, a one-line description and its reader (a function
``path -> Record``).  The registry imports every module of that package the first time it is
asked (the readers import their third-party libraries only when they read), so:

- the suffixes accepted in a run sheet's ``file`` column (:func:`file_pattern`, used by the
  run-sheet schema),
- the list of formats in ``data/raw/README.md`` (:func:`formats_markdown`; a test checks it is
  current), and
- the dispatch of :func:`read_record`

all come from the same place.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from smartrotor.errors import RecordError
from smartrotor.records.record import Record

Reader = Callable[[Path], Record]


@dataclass(frozen=True)
class Format:
    """A registered record format.

    Attributes
    ----------
    name : str
        Short name (``tdms``), also ``Record.format``.
    suffixes : tuple of str
        File suffixes, lower case with the dot (``(".tdms",)``); matched case-insensitively.
    description : str
        One line for the documentation (what writes such files, what is read).
    reader : callable
        ``reader(path) -> Record``; raises :class:`~smartrotor.errors.RecordError` naming the
        file for anything it cannot read.
    """

    name: str
    suffixes: tuple[str, ...]
    description: str
    reader: Reader


_REGISTRY: dict[str, Format] = {}
_LOADED = False


def register_format(name: str, suffixes: tuple[str, ...] | list[str],
                    description: str) -> Callable[[Reader], Reader]:
    """Register the decorated function as the reader of ``suffixes``.

    Parameters
    ----------
    name : str
        Short format name.
    suffixes : sequence of str
        File suffixes with the dot (``".lvm"``).
    description : str
        One line for the documentation.

    Raises
    ------
    ValueError
        If a suffix is already registered by another format (a programming error).
    """
    norm = tuple(s.lower() if s.startswith(".") else f".{s.lower()}" for s in suffixes)

    def decorate(reader: Reader) -> Reader:
        fmt = Format(name, norm, description, reader)
        for other in _REGISTRY.values():
            clash = set(other.suffixes) & set(norm)
            if clash and other.name != name:
                raise ValueError(f"suffix {sorted(clash)} of format {name!r} is already "
                                 f"registered by {other.name!r}")
        _REGISTRY[name] = fmt
        return reader

    return decorate


def formats() -> tuple[Format, ...]:
    """Every registered format, in the order of their names."""
    global _LOADED
    if not _LOADED:
        from smartrotor.records import formats as package

        for info in pkgutil.iter_modules(package.__path__):
            importlib.import_module(f"{package.__name__}.{info.name}")
        _LOADED = True
    return tuple(_REGISTRY[k] for k in sorted(_REGISTRY))


def suffixes() -> tuple[str, ...]:
    """Every registered file suffix (lower case, with the dot)."""
    return tuple(s for f in formats() for s in f.suffixes)


def format_of(path: str | Path) -> Format | None:
    """Return the format that reads ``path`` (by its suffix, any case), or None."""
    suffix = Path(path).suffix.lower()
    return next((f for f in formats() if suffix in f.suffixes), None)


def file_pattern() -> str:
    """Regular expression of a file name with a registered suffix, in any case.

    Written without inline flags (``[tT][dD][mM][sS]``) so that it means the same in every
    JSON-schema regex dialect.
    """
    def any_case(suffix: str) -> str:
        return "".join(f"[{c.lower()}{c.upper()}]" if c.isalpha() else re.escape(c)
                       for c in suffix[1:])

    return r"\.(" + "|".join(any_case(s) for s in suffixes()) + ")$"


def formats_markdown() -> str:
    """Return the table of supported formats for ``data/raw/README.md`` (Markdown)."""
    lines = ["| format | suffixes | read |", "|---|---|---|"]
    for f in formats():
        lines.append(f"| {f.name} | {', '.join(f'`{s}`' for s in f.suffixes)} | "
                     f"{f.description} |")
    return "\n".join(lines)


def _not_found(path: Path) -> str:
    """Why ``path`` is not a record file: a folder, a name that differs in case, or absent."""
    if path.is_dir():
        return "is a folder, not a record file"
    try:
        near = [p.name for p in path.parent.iterdir() if p.name.lower() == path.name.lower()]
    except OSError:
        near = []
    if near:
        return (f"record file not found; {near[0]!r} differs only in case (file names are "
                "case-sensitive)")
    return "record file not found"


def read_record(path: str | Path) -> Record:
    """Read a test record in any registered format (chosen by the file's suffix).

    Parameters
    ----------
    path : path-like
        The record file (``.tdms``, ``.lvm``, ``.csv``: see :func:`formats`).

    Returns
    -------
    Record
        Channels in the file's units, with their rates, the file's SHA-256 and its format.

    Raises
    ------
    RecordError
        If the file does not exist, has an unknown suffix, or its reader refuses it (the
        message names the file).
    """
    path = Path(path)
    if not path.is_file():
        raise RecordError(f"{path}: {_not_found(path)}")
    fmt = format_of(path)
    if fmt is None:
        raise RecordError(f"{path}: unknown record format {path.suffix!r} "
                          f"(expected {', '.join(suffixes())})")
    return fmt.reader(path)
