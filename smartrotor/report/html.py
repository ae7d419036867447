"""HTML rendering of the report: the jinja2 environment and the formatting of numbers for people.

Every template is **autoescaped** (``autoescape=True``: the templates are named ``*.html.j2``,
which :func:`jinja2.select_autoescape` with ``["html"]`` would not match).  All text from
``data/raw/`` — campaign and series names, run ids, notes, file and channel names, quality-flag
and error messages, rotor names and notes — is untrusted and reaches the page only through the
escaping of the template; no filter here marks user text safe.  The only markup inserted
unescaped is what the package itself generated: figures as base64 ``data:`` URIs (which cannot
hold markup) and the fixed symbols of :data:`SYMBOLS`.
"""

from __future__ import annotations

import base64
import datetime as _dt
import math
import os
from typing import Any

import jinja2
from markupsafe import Markup

from smartrotor.fileio import finite_number

#: people's names of the identified parameters: (symbol as HTML, description)
SYMBOLS = {
    "zeta": (Markup("&zeta;"), "actuator modal damping ratio"),
    "mu_bearing": (Markup("&mu;<sub>bearing</sub>"), "hinge friction coefficient, thrust bearing"),
    "mu_no_bearing": (Markup("&mu;<sub>no&nbsp;bearing</sub>"),
                      "hinge friction coefficient, no thrust bearing"),
}


def generated_time() -> str:
    """Return the page's "generated" time (UTC), or ``SOURCE_DATE_EPOCH``'s when it is set.

    ``SOURCE_DATE_EPOCH`` (the reproducible-builds convention, seconds since 1970) makes pages
    byte-reproducible, e.g. to compare a cluster run with a local one.
    """
    epoch = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    when = (_dt.datetime.fromtimestamp(int(epoch), _dt.UTC) if epoch.isdigit()
            else _dt.datetime.now(_dt.UTC))
    return when.strftime("%Y-%m-%d %H:%M UTC")


#: explicit bidi embeddings and overrides (LRE, RLE, LRO, RLO), closed by PDF (U+202C)
_BIDI_EMBED = "\u202a\u202b\u202d\u202e"
#: bidi isolates (LRI, RLI, FSI), closed by PDI (U+2069)
_BIDI_ISOLATE = "\u2066\u2067\u2068"


def close_bidi(text: str) -> str:
    """Return ``text`` with every bidi embedding, override or isolate it opens closed at its end.

    A run id or note holding U+202E (right-to-left override) would otherwise reverse the page's
    own text after it, up to the end of the paragraph.  The characters stay as typed; the
    terminators appended (PDI for each isolate, then PDF for each embedding or override) end
    their effect with the text.  A terminator without an opener is ignored by the Unicode bidi
    algorithm.

    Parameters
    ----------
    text : str
        Untrusted text.
    """
    isolates = sum(text.count(c) for c in _BIDI_ISOLATE)
    embeds = sum(text.count(c) for c in _BIDI_EMBED)
    if not isolates and not embeds:
        return text
    return text + "\u2069" * isolates + "\u202c" * embeds


def _finalize(value: Any) -> Any:
    """Every ``{{ ... }}`` of the templates: plain text gets its bidi controls closed."""
    if isinstance(value, str) and not isinstance(value, Markup):
        return close_bidi(value)
    return value


def environment() -> jinja2.Environment:
    """Return the jinja2 environment (package templates, autoescape on, strict undefined).

    Every text a template prints is escaped and has its bidi controls closed
    (:func:`close_bidi`).
    """
    env = jinja2.Environment(
        loader=jinja2.PackageLoader("smartrotor", "data/templates"),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        finalize=_finalize,
    )
    env.filters["num"] = format_number
    env.filters["interval"] = format_interval
    env.filters["fixed"] = format_fixed
    env.filters["sha"] = short_sha
    return env


def format_number(value: Any, digits: int = 4) -> str:
    """Format a number with ``digits`` significant figures (strings and booleans unchanged).

    None, a blank or a non-finite number gives an empty cell; a numeric string is formatted as
    a number.  The result is plain text: the template escapes it.

    Parameters
    ----------
    value : Any
        The number (or text, bool, None).
    digits : int
        Significant figures.
    """
    if value is None or (isinstance(value, str) and not value.strip()):
        return ""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int):
        return str(value)
    number = finite_number(value)
    if number is None:
        if isinstance(value, str):
            try:
                float(value)
            except ValueError:
                return value
        return ""
    if isinstance(value, str) and value.strip().lstrip("-").isdigit():
        return value.strip()
    text = f"{number:.{digits}g}"
    return text.replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def format_fixed(value: Any, digits: int = 4, like: Any = None) -> str:
    """Format a number to ``digits`` significant figures keeping trailing zeros (``0.2000``).

    With ``like``, to the decimal places of ``like`` at ``digits`` significant figures: an
    interval's bounds carry the decimals of their value (``0.3702 | 0.3700 – 0.3703``, not
    ``0.37 – 0.3703``).  Outside 1e-4 … 1e6 (or for ``like`` there) as :func:`format_number`.

    Parameters
    ----------
    value : Any
        The number.
    digits : int
        Significant figures (of ``like`` when given).
    like : Any, optional
        The number whose decimal places to use.
    """
    number = finite_number(value)
    ref = finite_number(like) if like is not None else number
    if number is None or ref is None or not 1e-4 <= abs(ref) < 1e6:
        return format_number(value, digits)
    # the decimals of the value as rounded (0.99996 -> 1.000, not 1.0000)
    rounded = float(f"{abs(ref):.{digits}g}")
    decimals = max(0, digits - 1 - math.floor(math.log10(rounded)))
    return f"{number:.{decimals}f}"


def format_interval(low: Any, high: Any, digits: int = 4, like: Any = None) -> str:
    """``"low – high"``, or ``"no finite interval"`` when a bound is missing or infinite.

    An interval bound never prints as 0 or blank in place of a missing value.

    Parameters
    ----------
    low, high : float or str or None
        The interval's bounds.
    digits : int
        Significant figures.
    like : float, optional
        The interval's value: the bounds get its decimal places (:func:`format_fixed`).
    """
    lo, hi = finite_number(low), finite_number(high)
    if lo is None or hi is None or hi < lo:
        return "no finite interval"
    if like is not None:
        return f"{format_fixed(lo, digits, like)} – {format_fixed(hi, digits, like)}"
    return f"{format_number(lo, digits)} – {format_number(hi, digits)}"


def short_sha(digest: Any, n: int = 12) -> str:
    """First ``n`` hex digits of a SHA-256 (the full digest is in the page's title text).

    Parameters
    ----------
    digest : str
        A hex digest.
    n : int
        Digits kept.
    """
    text = str(digest or "")
    return text[:n] + "…" if len(text) > n else text


def data_uri(payload: bytes, mime: str) -> str:
    """Return a ``data:`` URI of ``payload`` (base64): figures embedded in the page.

    Parameters
    ----------
    payload : bytes
        The file's content.
    mime : str
        Its media type (``image/svg+xml``).
    """
    return f"data:{mime};base64,{base64.b64encode(payload).decode('ascii')}"


#: people's words for the ``status`` column of ``identified.csv`` that is not ``ok``
STATUS_WORDS = {"not_identifiable": "not identifiable", "at_bound": "at bound",
                "no_interval": "not identifiable", "no_data": "no data", "failed": "failed"}


def identified_view(row: dict[str, Any]) -> dict[str, Any]:
    """Return a row of ``identified_parameters.csv`` as people read it.

    The row's ``status`` column (``docs/identification.md``) is taken as it is — a parameter
    whose status is not ``ok`` is never shown as identified, whatever its value and interval —
    and its ``reason`` is shown beside it.  Without a status column (older tables) the value
    and interval decide.

    Parameters
    ----------
    row : dict
        One row of ``identified_parameters.csv`` (strings, as read).

    Returns
    -------
    dict
        ``symbol`` (markup), ``description``, ``value`` (3–4 significant digits),
        ``interval`` (or the reason there is none), ``status`` (``identified``,
        ``not identifiable``, ``at bound``, ``no data``, ``not identified``, ``failed``),
        ``reason`` (why not identified, from the table), ``method``, ``n``, ``campaign``.
    """
    name = str(row.get("parameter") or "")
    symbol, description = SYMBOLS.get(name, (name or "—", ""))
    value = finite_number(row.get("value"))
    method = str(row.get("method") or "")
    column = str(row.get("status") or "").strip().lower()
    reason = str(row.get("reason") or "")
    out = {"campaign": row.get("campaign") or "", "parameter": name, "symbol": symbol,
           "description": description, "method": method, "n": row.get("n") or "",
           "value_raw": value, "reason": reason}
    failed = column == "failed" or method.startswith("failed")
    if value is None or failed:
        out.update(value="" if value is None else format_number(value), interval="",
                   status="failed" if failed else STATUS_WORDS.get(column, "not identified"))
        return out
    interval = format_interval(row.get("ci_low"), row.get("ci_high"), like=value)
    status = "identified"
    lo, hi = finite_number(row.get("ci_low")), finite_number(row.get("ci_high"))
    if interval == "no finite interval":
        status = "not identifiable"
    elif lo is not None and hi is not None and value > 0 and (hi - lo) > 2.0 * value:
        status = "not identifiable"   # the 95 % interval is wider than the value itself ×2
    if column and column != "ok":
        status = STATUS_WORDS.get(column, column.replace("_", " "))
    out.update(value=format_fixed(value), interval=interval, status=status)
    return out


__all__ = ["STATUS_WORDS", "SYMBOLS", "close_bidi", "data_uri", "environment", "format_interval",
           "format_number", "identified_view", "short_sha"]
