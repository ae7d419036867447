"""The report's front page ``reports/index.html``: campaigns, identified parameters, rotors.

The page is static HTML (jinja2 template shipped as package data, autoescaped); nothing is
fetched from the network when it is opened.  One line per campaign (records, failures,
predictions, errors, a banner when its data are synthetic, a link to its page), the identified
parameters of every campaign as people read them (symbol, 3–4 significant digits, the 95 %
interval or why there is none), and every parameter of each rotor configuration — in SI and in
the unit the rotor file gave it — in a collapsed ``<details>`` table.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from smartrotor._version import __version__
from smartrotor.config import Rotor
from smartrotor.fileio import atomic_write_text, read_csv
from smartrotor.report.html import environment, format_number, generated_time, identified_view

__all__ = ["campaign_summary", "flatten_parameters", "format_number", "rotor_section",
           "write_index"]


def _count(n: int, noun: str) -> str:
    """Return ``"1 record"`` / ``"3 records"``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _environment():  # kept for callers of the old private name
    return environment()


def flatten_parameters(table: Mapping[str, Any], prefix: str = "") -> list[dict[str, Any]]:
    """Flatten a nested parameter table (see :func:`smartrotor.config.parameter_table`) to rows.

    Parameters
    ----------
    table : mapping
        Nested parameter table (``{value, unit, source, note}`` leaves).
    prefix : str
        Dotted prefix of the keys (used in the recursion).

    Returns
    -------
    list of dict
        ``{"key", "value", "unit", "source", "note"}`` in file order.
    """
    rows: list[dict[str, Any]] = []
    for key, node in table.items():
        dotted = f"{prefix}{key}"
        if isinstance(node, Mapping) and "value" in node and "source" in node:
            rows.append({"key": dotted, **{k: node.get(k, "") for k in
                                          ("value", "unit", "source", "note")}})
        elif isinstance(node, Mapping):
            rows.extend(flatten_parameters(node, dotted + "."))
        elif isinstance(node, list):
            for i, item in enumerate(node):
                rows.extend(flatten_parameters(item, f"{dotted}[{i}]."))
    return rows


def _given(value: Any, unit: str, given: Any, given_unit: str) -> str:
    """Return the value as the rotor file gave it (``54 mil``) if its unit is not SI."""
    if given is None or not given_unit or given_unit == unit:
        return ""
    return f"{format_number(given)} {given_unit}"


def rotor_section(rotor: Rotor | Mapping[str, Any]) -> dict[str, Any]:
    """Template context for one rotor configuration (a :class:`Rotor` or its parameter table).

    From a Rotor, each row also carries ``given``: the value in the file's own unit beside SI
    (``54 mil`` beside 0.001372 m).

    Parameters
    ----------
    rotor : Rotor or mapping
        The configuration or its parameter table.
    """
    if isinstance(rotor, Rotor):
        rows = [{"key": p.key, "value": p.value, "unit": p.unit, "source": p.source,
                 "note": p.note, "given": _given(p.value, p.unit, p.given, p.given_unit)}
                for p in rotor.provenance.values()]
        name, description, source = rotor.name, rotor.description, rotor.source_file
    else:
        rows = [{**r, "given": ""} for r in flatten_parameters(
            {k: v for k, v in rotor.items() if k not in ("name", "description")})]
        name, description, source = rotor["name"], rotor["description"], ""
    counts: dict[str, int] = {}
    for row in rows:
        counts[row["source"]] = counts.get(row["source"], 0) + 1
    return {"name": name, "description": description, "rows": rows, "counts": counts,
            "source_file": Path(source).name if source else ""}


def campaign_summary(processed: str | Path, campaign_dir: str | Path | None = None
                     ) -> dict[str, Any]:
    """One line per campaign for the index: records processed, flagged and failed.

    Parameters
    ----------
    processed : path-like
        ``data/processed/<campaign>`` with ``test_points.csv``, ``ringdowns.csv`` and (if the
        model was run) ``predictions.csv``.
    campaign_dir : path-like, optional
        ``data/raw/<campaign>``: its ``synthetic`` label and description, and the error if its
        ``campaign.yaml`` is invalid.

    Returns
    -------
    dict
        ``name`` (the folder), ``title`` (the campaign's name in campaign.yaml), ``href``
        (empty: the caller sets it), ``summary``, ``synthetic``,
        ``description``, ``error``, ``n_failed``.
    """
    folder = Path(processed)
    parts = []
    n_failed = 0
    for fname, label in (("test_points.csv", "response"), ("ringdowns.csv", "ring-down")):
        path = folder / fname
        if not path.exists():
            continue
        table = read_csv(path)
        failed = sum(1 for r in table if (r.get("status") or "ok") != "ok")
        n_failed += failed
        parts.append(f"{_count(len(table), label + ' record')}"
                     + (f" ({failed} failed)" if failed else ""))
    path = folder / "predictions.csv"
    if path.exists():
        table = read_csv(path)
        err = sum(1 for r in table if r.get("error"))
        parts.append(f"{_count(len(table), 'model prediction')}"
                     + (f" ({len(table) - err} ok, {err} with an error or warning)"
                        if err else ""))
    out = {"name": folder.name, "title": folder.name, "href": "", "summary": "; ".join(parts),
           "synthetic": False, "description": "", "error": "", "n_failed": n_failed}
    if campaign_dir is not None:
        from smartrotor.errors import SmartrotorError
        from smartrotor.records.campaign import load_campaign

        try:
            camp = load_campaign(campaign_dir)
            out.update(synthetic=camp.synthetic, title=camp.name,
                       description=str(camp.data.get("description", "")))
        except SmartrotorError as exc:
            out["error"] = str(exc)
    return out


def _failure(view: Mapping[str, Any]) -> str:
    """Return a failed identification as one line: parameter (method): reason."""
    if not view["reason"]:
        return str(view["method"])
    what = view["parameter"] or "identification"
    method = f" ({view['method']})" if view["method"] else ""
    return f"{what}{method}: {view['reason']}"


def write_index(path: str | Path, rotor_tables: Iterable[Rotor | Mapping[str, Any]],
                campaigns: Sequence[Mapping[str, Any]] = (),
                identified: Sequence[Mapping[str, Any]] = ()) -> Path:
    """Write ``reports/index.html``.

    Parameters
    ----------
    path : path-like
        Output file.
    rotor_tables : iterable of Rotor or mapping
        The rotor configurations (a :class:`Rotor` shows the file's own units beside SI) or
        their parameter tables (:func:`smartrotor.config.parameter_table`).
    campaigns : sequence of mapping
        One entry per campaign (:func:`campaign_summary` with ``href`` set): ``name``,
        ``href``, ``summary``, optional ``synthetic``, ``description``, ``error``, ``errors``
        (a failed campaign: every problem).
    identified : sequence of mapping
        Rows of ``identified_parameters.csv``; a row whose identification failed (no value,
        ``method`` "failed: ...") is listed under its campaign's errors.
    """
    views = [identified_view(dict(r)) for r in identified]
    camp_list = []
    for c in campaigns:
        entry = {"synthetic": False, "description": "", "error": "", "n_failed": 0,
                 "title": c.get("name"), **c}
        failures = [_failure(v) for v in views if v["status"] == "failed"
                    and v["campaign"] in (entry["name"], entry["title"])]
        entry["errors"] = [e for e in [*c.get("errors", ()), entry["error"], *failures] if e]
        camp_list.append(entry)
    page = environment().get_template("index.html.j2").render(
        version=__version__,
        generated=generated_time(),
        rotors=[rotor_section(t) for t in rotor_tables],
        campaigns=camp_list,
        identified=[v for v in views if v["status"] != "failed"],
        any_synthetic=any(c["synthetic"] for c in camp_list),
    )
    return atomic_write_text(path, page)
