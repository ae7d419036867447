"""Sensitivity of the validation rows to the assumed parameters -> docs/validation.md.

Run from the repository root (after docs/scripts/validation.py)::

    python docs/scripts/sensitivity.py [--report docs/validation.md] [--csv docs/sensitivity.csv]
                                       [--jobs 2]

Every numeric parameter of ``config/rotors/{froude,mach}.yaml`` whose source is ``assumed`` is
multiplied by 0.8 and by 1.2 in turn (the others held, derived values not re-derived, nothing
re-identified), and the validation items of that rotor (docs/scripts/validation.py: V1-V8 for the
Froude rotor, V9-V13 for the Mach rotor) are recomputed.  The table gives, per parameter and item,
the largest change of the item's numeric rows (relative to the baseline value, in %) for -20 %
and +20 %, and how many rows of the validation set change their verdict.  A second table switches
the physics options of issue 14 off one at a time (an ablation).  A lab should measure first the
property whose rows move most.

The tables replace the block between the markers ``<!-- sensitivity:begin -->`` and
``<!-- sensitivity:end -->`` of the validation report (validation.py keeps that block when it
regenerates the report); the change of every row is written to a CSV file beside it.  Nothing
here is tuned; the bands and items are those of docs/scripts/validation.py.
"""

from __future__ import annotations

import argparse
import copy
import datetime as _dt
import importlib.util
import math
import multiprocessing
import re
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import yaml

import smartrotor
from smartrotor.config import load_rotor, resolve_rotor_path, rotor_from_mapping
from smartrotor.errors import ConfigError, InputError
from smartrotor.fileio import atomic_write_text, write_csv

HERE = Path(__file__).resolve().parent
DEFAULT_REPORT = HERE.parent / "validation.md"
DEFAULT_CSV = HERE.parent / "sensitivity.csv"
BEGIN, END = "<!-- sensitivity:begin -->", "<!-- sensitivity:end -->"
FACTORS = (0.8, 1.2)


def _validation_module() -> Any:
    spec = importlib.util.spec_from_file_location("_validation_for_sensitivity",
                                                  HERE / "validation.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


VAL = _validation_module()

#: the validation items that depend on each rotor's configuration
ITEMS: dict[str, tuple[Callable, ...]] = {
    "froude": (VAL.item_v1, VAL.item_v2, VAL.item_v3, VAL.item_v4, VAL.item_v5, VAL.item_v6,
               VAL.item_v7, VAL.item_v8),
    "mach": (VAL.item_v9_v10, VAL.item_v11, VAL.item_v12, VAL.item_v13),
}

#: ablation of the physics switches of issue 14 (configuration keys and values)
ABLATIONS: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("thin-airfoil flap loads", "flap.load_effectiveness = 1", {"flap.load_effectiveness": 1.0}),
    ("two-dimensional (strip) flap loads", "analysis.flap_span_loads = strip",
     {"analysis.flap_span_loads": "strip"}),
    ("compressible indicial set at every Mach", "analysis.flap_indicial = compressible",
     {"analysis.flap_indicial": "compressible"}),
    ("incompressible (Jones) indicial set", "analysis.flap_indicial = incompressible",
     {"analysis.flap_indicial": "incompressible"}),
    ("camber lag of Hariharan & Leishman", "analysis.flap_indicial = hariharan-leishman",
     {"analysis.flap_indicial": "hariharan-leishman"}),
    ("no Prandtl-Glauert on the blade", "analysis.blade_compressibility = false",
     {"analysis.blade_compressibility": False}),
    ("no apparent mass on the blade", "analysis.blade_apparent_mass = false",
     {"analysis.blade_apparent_mass": False}),
    ("Theodorsen's shed wake on the blade", "analysis.blade_lift_deficiency = theodorsen",
     {"analysis.blade_lift_deficiency": "theodorsen"}),
    ("Loewy's returning wake on the blade", "analysis.blade_lift_deficiency = loewy",
     {"analysis.blade_lift_deficiency": "loewy"}),
)


def _row_key(row: Any) -> tuple[str, str, str]:
    return (row.item, row.condition, row.quantity)


def _numeric(value: Any) -> float | None:
    if value is None or isinstance(value, bool):
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def evaluate(name: str, rotor: Any) -> dict[tuple[str, str, str], Any]:
    """Rows of the rotor's validation items for a configuration ``rotor``.

    The key ``"unstable"`` holds the number of its predictions that are not stable (flutter or
    an unstable periodic orbit), ``"not converged"`` those that did not converge.
    """
    runner = VAL.Runner(log=lambda s: None, rotors={name: rotor})
    rows = VAL.run_items(ITEMS[name], runner)
    out: dict[Any, Any] = {_row_key(r): r for r in rows}
    out["unstable"] = sum(1 for x in runner.records if x.get("stable") is False)
    out["not converged"] = sum(1 for x in runner.records if x.get("converged") is False)
    return out


def _rows(result: dict) -> dict:
    return {k: v for k, v in result.items() if isinstance(k, tuple)}


def assumed_parameters(name: str) -> list[tuple[str, float, str]]:
    """Numeric ``assumed`` parameters of a bundled rotor: (dotted key, given value, unit)."""
    rotor = load_rotor(name)
    out = []
    for key, p in rotor.provenance.items():
        if p.source != "assumed" or isinstance(p.given, bool) or key.startswith("analysis."):
            continue
        if isinstance(p.given, (int, float)) and p.given != 0:
            out.append((key, float(p.given), p.given_unit))
    return out


def _set(data: dict, key: str, factor: float) -> None:
    node: Any = data
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", key)
    for part in parts[:-1]:
        node = node[int(part[1:-1])] if part.startswith("[") else node[part]
    leaf = node[parts[-1]]
    leaf["value"] = leaf["value"] * factor
    if isinstance(leaf["value"], float) and float(leaf["value"]).is_integer() and \
            parts[-1].startswith("n_"):
        leaf["value"] = int(leaf["value"])


def perturbed(name: str, key: str, factor: float) -> Any:
    """Return the bundled rotor ``name`` with the value of ``key`` multiplied by ``factor``."""
    path = resolve_rotor_path(name)
    data = copy.deepcopy(yaml.safe_load(path.read_text(encoding="utf-8")))
    _set(data, key, factor)
    return rotor_from_mapping(data, file=path.name, source_file=str(path))


def _change(base: Any, new: Any) -> tuple[float | None, bool]:
    """Relative change of a row's value [%] and whether its verdict changed."""
    flip = (base.passed is True) != (new.passed is True)
    b, n = _numeric(base.model), _numeric(new.model)
    if b is None or n is None or b == 0:
        return None, flip
    return 100.0 * (n - b) / abs(b), flip


def _task(args: tuple[str, str, float]) -> tuple[str, str, float, Any]:
    name, key, factor = args
    try:
        rotor = perturbed(name, key, factor)
    except (ConfigError, InputError) as exc:
        return name, key, factor, f"invalid: {exc}"
    try:
        return name, key, factor, evaluate(name, rotor)
    except Exception as exc:  # a failed evaluation is reported, not fatal
        return name, key, factor, f"error: {type(exc).__name__}: {exc}"


def _ablation_task(args: tuple[str, int]) -> tuple[str, int, Any]:
    name, i = args
    rotor = load_rotor(name).with_values(**ABLATIONS[i][2])
    try:
        return name, i, evaluate(name, rotor)
    except Exception as exc:
        return name, i, f"error: {type(exc).__name__}: {exc}"


def _items_of(rows: dict) -> list[str]:
    seen: list[str] = []
    for item, _, _ in _rows(rows):
        if item not in seen:
            seen.append(item)
    return seen


def _flips(base: dict, new: dict) -> str:
    """Verdict changes, with the number of unstable / unconverged predictions if any."""
    n = sum(_change(r, new[k])[1] for k, r in _rows(base).items() if k in new)
    extra = []
    if new.get("unstable"):
        extra.append(f"{new['unstable']} unstable")
    if new.get("not converged"):
        extra.append(f"{new['not converged']} n.c.")
    return str(n) + (f" ({', '.join(extra)})" if extra else "")


def _cell(base: dict, new: Any, item: str) -> tuple[str, int]:
    """Largest |change| of the item's numeric rows (signed) and the number of verdict flips."""
    if isinstance(new, str):
        return "—", 0
    worst: float | None = None
    flips = 0
    for key, row in _rows(base).items():
        if key[0] != item or key not in new:
            continue
        ch, flip = _change(row, new[key])
        flips += flip
        if ch is not None and (worst is None or abs(ch) > abs(worst)):
            worst = ch
    text = "·" if worst is None else (f"{worst:+.0f}" if abs(worst) >= 0.5 else "0")
    return text + ("*" if flips else ""), flips


def render(base: dict[str, dict], results: dict, ablations: dict, seconds: float,
           date: str) -> str:
    """Render the tables as a markdown block between the markers."""
    lines = [
        BEGIN,
        "## Sensitivity to the assumed parameters",
        "",
        "*Generated by `python docs/scripts/sensitivity.py` — do not edit by hand; every row's "
        "change is in [sensitivity.csv](sensitivity.csv).*",
        "",
        f"- smartrotor version: `{smartrotor.__version__}`; generated {date}; "
        f"{seconds:.0f} s.",
        "- Each numeric `assumed` value of the rotor file is multiplied by 0.8 and by 1.2, the "
        "others held (derived values are not re-derived and nothing is re-identified, so a "
        "calibration item may move too). Cells: the largest change of the item's numeric rows "
        "in % of the baseline value, for −20 % / +20 %; `*` marks a change of a row's verdict "
        "(pass ↔ fail); `·` an item with no numeric row affected; `—` an invalid perturbation "
        "(the configuration rejects it). Flips: rows of the validation set that change their "
        "verdict (−20 % / +20 %), with the number of predictions that are unstable or did not "
        "converge, if any (the baseline has none unstable). The discretisation (`analysis.*`) "
        "is not varied.",
        "",
    ]
    for name in ("froude", "mach"):
        items = _items_of(base[name])
        lines += [f"### {name.capitalize()} rotor ({', '.join(items)})", "",
                  "| parameter | value | " + " | ".join(items) + " | flips |",
                  "|---|---|" + "---|" * len(items) + "---|"]
        for key, value, unit in assumed_parameters(name):
            cells, flips = [], []
            for item in items:
                texts = []
                n_flip = 0
                for factor in FACTORS:
                    t, f = _cell(base[name], results[(name, key, factor)], item)
                    texts.append(t)
                    n_flip += f
                cells.append(" / ".join(texts))
            for factor in FACTORS:
                new = results[(name, key, factor)]
                flips.append("—" if isinstance(new, str) else _flips(base[name], new))
            shown = f"{value:g} {unit}".strip()
            lines.append(f"| `{key}` | {shown} | " + " | ".join(cells) + " | "
                         + " / ".join(flips) + " |")
        lines.append("")
    lines += ["### Ablation of the physics of issue 14", "",
              "Each switch of the new physics turned off (or to its alternative) alone; cells as "
              "above for the one change, flips: verdict changes in the rotor's items.", ""]
    for name in ("froude", "mach"):
        items = _items_of(base[name])
        lines += [f"{name.capitalize()} rotor:", "",
                  "| change | setting | " + " | ".join(items) + " | flips |",
                  "|---|---|" + "---|" * len(items) + "---|"]
        for i, (label, setting, _) in enumerate(ABLATIONS):
            new = ablations[(name, i)]
            cells = [_cell(base[name], new, item)[0] for item in items]
            flips = "—" if isinstance(new, str) else _flips(base[name], new)
            lines.append(f"| {label} | `{setting}` | " + " | ".join(cells) + f" | {flips} |")
        lines.append("")
    lines.append(END)
    return "\n".join(lines)


def csv_rows(base: dict[str, dict], results: dict) -> list[list[str]]:
    """Every row's change: rotor, parameter, factor, item, condition, quantity, values, flip."""
    out = [["rotor", "parameter", "factor", "item", "condition", "quantity", "baseline",
            "perturbed", "change_percent", "baseline_result", "perturbed_result"]]
    for (name, key, factor), new in results.items():
        for k, row in _rows(base[name]).items():
            if isinstance(new, str) or k not in new:
                note = new if isinstance(new, str) else "row missing (item raised)"
                out.append([name, key, f"{factor:g}", *k, VAL._fmt(row.model), note, "", "", ""])
                continue
            ch, _ = _change(row, new[k])
            out.append([name, key, f"{factor:g}", *k, VAL._fmt(row.model),
                        VAL._fmt(new[k].model), "" if ch is None else f"{ch:.2f}",
                        row.verdict.strip("*"), new[k].verdict.strip("*")])
    return out


def splice(report: str, block: str) -> str:
    """Put ``block`` between the markers of ``report`` (appended when there are none)."""
    if BEGIN in report and END in report:
        head, rest = report.split(BEGIN, 1)
        return head + block + rest.split(END, 1)[1]
    return report.rstrip("\n") + "\n\n" + block + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Compute the tables and write the report."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", type=Path, default=DEFAULT_REPORT,
                    help="validation report to put the tables in")
    ap.add_argument("--csv", type=Path, default=DEFAULT_CSV, help="every row's change")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes (fork)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    base = {name: evaluate(name, load_rotor(name)) for name in ITEMS}
    tasks = [(name, key, f) for name in ITEMS for key, _, _ in assumed_parameters(name)
             for f in FACTORS]
    abl = [(name, i) for name in ITEMS for i in range(len(ABLATIONS))]
    if args.jobs > 1 and "fork" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(args.jobs, mp_context=ctx) as ex:
            done = list(ex.map(_task, tasks, chunksize=4))
            done_abl = list(ex.map(_ablation_task, abl))
    else:
        done = [_task(t) for t in tasks]
        done_abl = [_ablation_task(t) for t in abl]
    results = {(n, k, f): r for n, k, f, r in done}
    ablations = {(n, i): r for n, i, r in done_abl}
    seconds = time.perf_counter() - t0
    date = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    block = render(base, results, ablations, seconds, date)
    report = args.report.read_text(encoding="utf-8") if args.report.exists() else ""
    atomic_write_text(args.report, splice(report, block))
    table = csv_rows(base, results)
    write_csv(args.csv, table[0], [dict(zip(table[0], r, strict=True)) for r in table[1:]])
    print(f"wrote {args.report} and {args.csv} in {seconds:.0f} s ({len(tasks)} perturbations)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
