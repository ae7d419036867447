"""Validation report of the coupled model against Koratkar & Chopra (2000) -> docs/validation.md.

Run from the repository root (uses the installed / importable ``smartrotor`` package)::

    python docs/scripts/validation.py [--output docs/validation.md]

Every validation item V1-V13 of the paper (and, in a separate table, the calibration items the
configurations were tuned to) is computed with :func:`smartrotor.physics.model.predict`, compared
with the paper's value and judged against a band that is declared *before* any model output is
seen: the bands live in :data:`BANDS` below and are copied into the report.  Nothing is tuned here.

The paper's values are copied (with their section / figure) from Koratkar & Chopra (2000),
"Analysis and Testing of Mach-Scaled Rotor with Trailing-Edge Flaps", AIAA J. 38(7); the
project may not read ``/work/shared`` at run time, so the numbers live in this file.

The script never stops half-way: a prediction that raises becomes an ``error`` row and the
report is still written (atomically, :func:`smartrotor.fileio.atomic_write_text`).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import time
import traceback
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import smartrotor
from smartrotor.config import Rotor, load_rotor
from smartrotor.fileio import atomic_write_text
from smartrotor.physics.model import Prediction, predict
from smartrotor.physics.structure.bender import static_performance
from smartrotor.physics.structure.blade import blade_model, blade_modes
from smartrotor.units import rpm_to_rad_s

LB_TO_N = 4.4482216152605  # [N/lb]
DEFAULT_OUTPUT = Path(__file__).resolve().parents[1] / "validation.md"

# --------------------------------------------------------------------------------------------
# Bands (declared up front; see BAND_RATIONALE, which is copied into the report)
# --------------------------------------------------------------------------------------------

#: Relative tolerance of a single numeric value.  The paper states no numerical tolerance; it
#: calls its own analysis-vs-test agreement "good correlation" (Figs. 14, 15, 26, 27) and itself
#: over-predicts the 3/rev thrust (Fig. 16).  +-20 % is the project's declared band for a model
#: whose unknown parameters are *assumed* (not measured) values.
REL_TOL = 0.20
#: Margin on a range the paper states ("+-4 to +-8 deg"): the range widened by 10 % at each end.
RANGE_MARGIN = 0.10
#: "approximately 180 deg out of phase" (V8): phase difference within 180 +- 30 deg.
PHASE_TOL_DEG = 30.0
#: "combined much smaller than either" (V8): combined < 0.5 x the smaller of the two.
MUCH_SMALLER = 0.5
#: "approximately 0" (V7, mass-balanced flap): |change| below a fifth of the unbalanced effect.
NEAR_ZERO_PCT = 0.2 * 11.5
#: "no significant loss up to 900 rpm" (C8): at least 85 % of the 0-rpm amplitude.
NO_LOSS_FRACTION = 0.85
#: The calibration set is tuned to within this (issue 14), reported beside the +-20 % band.
CAL_TOL = 0.10

#: How two statements of the paper are read (each justified by the paper's own sentence).
READINGS = """\
- **V5, oscillatory thrust, per active blade.** The paper (sec. IV.A.2, Fig. 16): "The steady
  rotor thrust per blade at 6 deg collective is 6 lb (26.68 N). A ±0.6 lb of oscillatory thrust
  (Fig. 16) equates to 10% of steady thrust". The 10 % only follows if the ±0.6 lb is compared
  with the thrust *per blade*, and Fig. 9 speaks of "the active blade"; the rows therefore use the
  root vertical shear of the actuated blade and the steady thrust per blade (the value for both
  blades actuated in phase, 2 × root shear, is given in the detail).
- **V12, optimum arm over 1–5/rev.** The paper (sec. V.E): "The design goal for the Mach-scaled
  smart rotor is to achieve ±4 to ±8 deg of trailing-edge-flap deflection in hover in the 1-5/rev
  frequency range. ... The optimum linkage arm length for the Mach-scaled configuration was found
  to be 80 mils." The optimum is stated for the goal, a deflection to be reached at every
  harmonic from 1 to 5/rev, and no harmonic is named; the row takes the arm that maximises the
  smallest half peak-to-peak amplitude over 1–5/rev (max-min). The optimum is the impedance match
  d_opt ≈ √(k_ext/k_b) of the external hinge stiffness k_ext with the bender tip stiffness k_b:
  a stiffer external load gives a *longer* arm, a softer one a shorter arm."""

BAND_RATIONALE = f"""\
Bands are fixed in `docs/scripts/validation.py` (constants `REL_TOL`, `RANGE_MARGIN`, ...) before
the model is run; they are not adjusted to the results.

| band | used for | rule | why |
|---|---|---|---|
| rel ±{REL_TOL:.0%} | single numbers (V2, V3, V4 end points, V5, V6, V7, V9, V10, V12, \
V13; C-items) | \\|model − paper\\| ≤ {REL_TOL:.0%} of \\|paper\\| | the paper states no \
tolerance; it calls its own analysis-vs-test agreement "good correlation" (Figs. 14, 15, 26, \
27) while its analysis \
over-predicts the 3/rev thrust (Fig. 16). ±20 % is the project's declared level for a \
model whose unknown properties are assumed, not measured. For V6/V7 the band applies to the \
percentage change \
itself (7.4 % → [5.9, 8.9] %), a demanding test of a differential effect. |
| range +{RANGE_MARGIN:.0%} | "±4 to ±8 deg" (V1), "±5 to ±10 deg" (V11) | every harmonic inside \
[lo·(1−{RANGE_MARGIN:.0%}), hi·(1+{RANGE_MARGIN:.0%})] | the paper gives a range, not values per \
harmonic; the margin allows for reading "±4" as a rounded figure |
| trend | "3/rev largest" (V3), "increasing trend" (V4) | V3: 3/rev shear is the largest \
of 1–5/rev; V4: tip twist non-decreasing from 1 to 5/rev | the paper's own wording (sec. IV) |
| phase ±{PHASE_TOL_DEG:.0f}° | "approximately 180 deg out of phase" (V8) | \
\\|Δφ\\| ∈ [{180 - PHASE_TOL_DEG:.0f}, 180]° | "approximately" read as within a twelfth of a cycle |
| much smaller | "combined much smaller than either" (V8) | combined < {MUCH_SMALLER} × min(lift, \
moment) | "much smaller" read as less than half |
| near zero | "does not affect" (V7, mass-balanced) | \\|change\\| ≤ \
{NEAR_ZERO_PCT:.1f} % | a fifth of the 11.5 % effect the paper reports for the unbalanced flap |
| ≥ {NO_LOSS_FRACTION:.0%} | "no significant loss up to 900 rpm" (C8) | A(900 rpm) ≥ \
{NO_LOSS_FRACTION:.0%} A(0 rpm) | as set in the task brief |

Amplitudes of the flap are compared as **half peak-to-peak** of the periodic solution
(`flap_half_peak_to_peak_deg`), the paper's definition ("±" amplitudes); the first-harmonic
amplitude is listed beside it. Loads and twist are first-harmonic amplitudes at the drive
frequency (the only ones the model reports)."""


@dataclass(frozen=True)
class Band:
    """A predeclared acceptance band.

    Attributes
    ----------
    kind : str
        ``"rel"`` (``|model - target| <= tol |target|``), ``"range"`` (``lo <= model <= hi``),
        ``"min"`` (``model >= lo``), ``"max"`` (``|model| <= hi``) or ``"true"`` (a boolean
        trend statement that must hold).
    target : float
        Paper value for ``"rel"``.
    tol : float
        Relative tolerance for ``"rel"`` [-].
    lo, hi : float
        Limits for ``"range"``, ``"min"``, ``"max"``.
    """

    kind: str
    target: float = math.nan
    tol: float = REL_TOL
    lo: float = -math.inf
    hi: float = math.inf

    def describe(self, unit: str = "") -> str:
        """Short human-readable statement of the band."""
        u = f" {unit}" if unit else ""
        if self.kind == "rel":
            lo, hi = sorted((self.target * (1 - self.tol), self.target * (1 + self.tol)))
            return f"±{self.tol:.0%} → [{_fmt(lo)}, {_fmt(hi)}]{u}"
        if self.kind == "range":
            return f"[{_fmt(self.lo)}, {_fmt(self.hi)}]{u}"
        if self.kind == "min":
            return f"≥ {_fmt(self.lo)}{u}"
        if self.kind == "max":
            return f"\\|x\\| ≤ {_fmt(self.hi)}{u}"
        if self.kind == "true":
            return "statement holds"
        raise ValueError(f"unknown band kind {self.kind!r}")


def rel_band(target: float, tol: float = REL_TOL) -> Band:
    """Relative band ``target (1 +- tol)``."""
    return Band("rel", target=target, tol=tol)


def range_band(lo: float, hi: float, margin: float = RANGE_MARGIN) -> Band:
    """Return the paper's range ``[lo, hi]`` widened by ``margin`` (relative) at each end."""
    return Band("range", lo=lo * (1 - margin), hi=hi * (1 + margin))


def judge(band: Band, value: float | bool | None) -> bool | None:
    """Pass/fail of ``value`` against a predeclared band (None when there is no value).

    A non-finite value fails (it is never "inside" a band).
    """
    if value is None:
        return None
    if band.kind == "true":
        return bool(value)
    v = float(value)
    if not math.isfinite(v):
        return False
    if band.kind == "rel":
        return abs(v - band.target) <= band.tol * abs(band.target)
    if band.kind == "range":
        return band.lo <= v <= band.hi
    if band.kind == "min":
        return v >= band.lo
    if band.kind == "max":
        return abs(v) <= band.hi
    raise ValueError(f"unknown band kind {band.kind!r}")


def error_text(band: Band, value: float | bool | None) -> str:
    """Error of ``value`` relative to the band (relative error, or distance outside a range)."""
    if value is None or isinstance(value, bool) or band.kind == "true":
        return "—"
    v = float(value)
    if not math.isfinite(v):
        return "n/a"
    if band.kind == "rel":
        return f"{(v - band.target) / band.target:+.1%}"
    if band.kind in ("range", "min", "max"):
        lo = band.lo if band.kind != "max" else -band.hi
        if v < lo:
            return f"{v - lo:+.3g} below"
        if v > band.hi:
            return f"{v - band.hi:+.3g} above"
        return "inside"
    return "—"


def _fmt(x: float | bool | None, digits: int = 3) -> str:
    if x is None:
        return "—"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    return f"{x:.{digits}g}"


# --------------------------------------------------------------------------------------------
# Rows and the prediction runner
# --------------------------------------------------------------------------------------------

@dataclass
class Row:
    """One line of a results table."""

    item: str
    condition: str
    quantity: str
    paper: str
    model: float | bool | None
    band: Band
    unit: str = ""
    detail: str = ""
    converged: bool | None = None
    error: str = ""

    @property
    def passed(self) -> bool | None:
        """Pass/fail (None for an error row)."""
        return None if self.error else judge(self.band, self.model)

    @property
    def verdict(self) -> str:
        """``pass``, ``FAIL`` or ``error``."""
        p = self.passed
        return "error" if p is None else ("pass" if p else "**FAIL**")

    def cells(self) -> list[str]:
        """Markdown cells in the order of :data:`COLUMNS`."""
        model = (f"error: {self.error}" if self.error
                 else f"{_fmt(self.model)}{' ' + self.unit if self.unit and not isinstance(self.model, bool) else ''}")  # noqa: E501
        conv = "—" if self.converged is None else ("yes" if self.converged else "**no**")
        return [self.item, self.condition, self.quantity, self.paper, model,
                error_text(self.band, None if self.error else self.model),
                self.band.describe(self.unit), self.verdict, conv, self.detail]


COLUMNS = ["item", "condition", "quantity", "paper", "model", "error", "band", "result",
           "converged", "detail"]


@dataclass
class Runner:
    """Runs and caches predictions; records wall-clock time and convergence of each.

    ``rotors`` replaces a bundled configuration by name (``"froude"``, ``"mach"``) with another
    :class:`~smartrotor.config.Rotor`, e.g. a perturbed one (docs/scripts/sensitivity.py).
    """

    log: Callable[[str], None] = print
    cache: dict[tuple, Prediction] = field(default_factory=dict)
    records: list[dict[str, Any]] = field(default_factory=list)
    rotors: dict[str, Rotor] = field(default_factory=dict)

    def rotor(self, name: str) -> Rotor:
        """Return the configuration used for ``name``."""
        if name not in self.rotors:
            self.rotors[name] = load_rotor(name)
        return self.rotors[name]

    def static(self, name: str, ac_bias: float) -> Any:
        """Return the static bender performance at 95 V rms and ``ac_bias``."""
        return static_performance(self.rotor(name), ac_bias=ac_bias)

    def predict(self, **kwargs: Any) -> Prediction:
        """Call :func:`smartrotor.predict` with caching; exceptions propagate to the item."""
        key = tuple(sorted(kwargs.items()))
        if key in self.cache:
            return self.cache[key]
        t0 = time.perf_counter()
        call = dict(kwargs)
        if isinstance(call.get("rotor"), str):
            call["rotor"] = self.rotor(call["rotor"])
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                p = predict(**call)
        except Exception as exc:
            dt = time.perf_counter() - t0
            self.records.append({"kwargs": kwargs, "seconds": dt, "converged": None,
                                 "error": f"{type(exc).__name__}: {exc}"})
            self.log(f"    predict({_kw(kwargs)}) raised {type(exc).__name__}: {exc}")
            raise
        dt = time.perf_counter() - t0
        self.records.append({"kwargs": kwargs, "seconds": dt, "converged": p.converged,
                             "stable": p.stable, "growth": p.max_growth_rate_1_per_s,
                             "error": ""})
        self.log(f"    predict({_kw(kwargs)}) {dt:.2f} s, converged={p.converged}")
        self.cache[key] = p
        return p


def _kw(kwargs: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in kwargs.items())


def _amp(p: Prediction) -> float:
    """Flap amplitude compared with the paper: half peak-to-peak [deg]."""
    return p.flap_half_peak_to_peak_deg


def _flapdetail(p: Prediction) -> str:
    return f"1st harmonic {p.flap_amplitude_deg:.3g} deg"


def _all_converged(ps: Sequence[Prediction]) -> bool:
    return all(p.converged for p in ps)


# --------------------------------------------------------------------------------------------
# Conditions of the paper
# --------------------------------------------------------------------------------------------

FROUDE_900 = dict(rotor="froude", rpm=900.0)
FROUDE_900_6DEG = dict(rotor="froude", rpm=900.0, collective_deg=6.0)
MACH_2000_VAC = dict(rotor="mach", rpm=2000.0, environment="vacuum", bearing=True, ac_bias=3.0)
MACH_2000_HOVER = dict(rotor="mach", rpm=2000.0, collective_deg=6.0, bearing=True,
                       ac_bias=3.0)
HARMONICS = (1, 2, 3, 4, 5)
#: V12 sweep: linkage arm [mil] (declared up front); the criterion is over 1-5/rev (READINGS),
#: 4/rev is shown beside it (the reading of the first version of this report).
V12_ARMS_MIL = tuple(range(40, 161, 10))
V12_HARMONIC = 4


# --------------------------------------------------------------------------------------------
# Validation items
# --------------------------------------------------------------------------------------------

def item_v1(r: Runner) -> list[Row]:
    """V1: Froude 900 rpm, 0 deg collective, 1-5/rev: flap amplitude +-4 to +-8 deg (test)."""
    rows = []
    for n in HARMONICS:
        p = r.predict(**FROUDE_900, harmonic=n)
        rows.append(Row("V1", f"Froude 900 rpm, 0° coll., {n}/rev", "flap amplitude (½ p-p)",
                        "±4 to ±8 deg (test)", _amp(p), range_band(4.0, 8.0), "deg",
                        _flapdetail(p), p.converged))
    return rows


def item_v2(r: Runner) -> list[Row]:
    """V2: Froude 900 rpm, 4/rev: flap amplitude +-6 deg (test, 0 deg collective)."""
    p = r.predict(**FROUDE_900, harmonic=4)
    return [Row("V2", "Froude 900 rpm, 0° coll., 4/rev", "flap amplitude (½ p-p)",
                "±6 deg (test)", _amp(p), rel_band(6.0), "deg", _flapdetail(p), p.converged)]


V3_PAPER_LB = {1: 0.35, 2: 0.35, 3: 0.8, 4: 0.35, 5: 0.5}


def item_v3(r: Runner) -> list[Row]:
    """V3: Froude 900 rpm, 6 deg: oscillatory root vertical shear (analysis, Fig. 9)."""
    rows = []
    ps = {n: r.predict(**FROUDE_900_6DEG, harmonic=n) for n in HARMONICS}
    for n, p in ps.items():
        target = V3_PAPER_LB[n] * LB_TO_N
        rows.append(Row("V3", f"Froude 900 rpm, 6° coll., {n}/rev", "root vertical shear",
                        f"±{V3_PAPER_LB[n]} lb = {target:.3g} N (analysis)",
                        p.root_vertical_shear_amplitude_N, rel_band(target), "N",
                        f"phase {p.root_vertical_shear_phase_deg:+.0f}°", p.converged))
    shear = {n: p.root_vertical_shear_amplitude_N for n, p in ps.items()}
    largest = max(shear, key=shear.get)
    rows.append(Row("V3", "Froude 900 rpm, 6° coll., 1–5/rev", "trend: 3/rev shear largest",
                    "3/rev largest (analysis)", largest == 3, Band("true"), "",
                    f"largest at {largest}/rev", _all_converged(list(ps.values()))))
    return rows


def item_v4(r: Runner) -> list[Row]:
    """V4: Froude 900 rpm, 6 deg: tip twist +-0.11 deg (1/rev) rising to +-0.45 deg (5/rev)."""
    ps = {n: r.predict(**FROUDE_900_6DEG, harmonic=n) for n in HARMONICS}
    tw = {n: p.tip_twist_amplitude_deg for n, p in ps.items()}
    rows = [
        Row("V4", "Froude 900 rpm, 6° coll., 1/rev", "tip twist", "±0.11 deg (analysis)",
            tw[1], rel_band(0.11), "deg", "", ps[1].converged),
        Row("V4", "Froude 900 rpm, 6° coll., 5/rev", "tip twist", "±0.45 deg (analysis)",
            tw[5], rel_band(0.45), "deg", "", ps[5].converged),
    ]
    seq = [tw[n] for n in HARMONICS]
    rising = all(b >= a for a, b in zip(seq, seq[1:], strict=False))
    rows.append(Row("V4", "Froude 900 rpm, 6° coll., 1–5/rev", "trend: twist rising with harmonic",
                    "increasing trend (analysis)", rising, Band("true"), "",
                    "1..5/rev: " + ", ".join(f"{v:.3g}" for v in seq) + " deg",
                    _all_converged(list(ps.values()))))
    return rows


def item_v5(r: Runner) -> list[Row]:
    """V5: Froude 900 rpm, 6 deg, 3-5/rev: oscillatory thrust about +-0.6 lb, ~10 % of steady.

    Read per active blade (see READINGS): the root vertical shear of the one actuated blade,
    compared with the steady thrust *per blade* as the paper does.
    """
    target = 0.6 * LB_TO_N
    rows = []
    ps = {n: r.predict(**FROUDE_900_6DEG, harmonic=n) for n in (3, 4, 5)}
    for n, p in ps.items():
        rows.append(Row("V5", f"Froude 900 rpm, 6° coll., {n}/rev",
                        "oscillatory thrust of the active blade (root shear)",
                        f"≈±0.6 lb = {target:.3g} N (test)", p.root_vertical_shear_amplitude_N,
                        rel_band(target), "N",
                        f"both blades in phase: {p.thrust_amplitude_N:.3g} N", p.converged))
    ratios = [p.root_vertical_shear_amplitude_N / p.steady_thrust_per_blade_N
              for p in ps.values()]
    mean = sum(ratios) / len(ratios)
    rows.append(Row("V5", "Froude 900 rpm, 6° coll., mean of 3–5/rev",
                    "oscillatory / steady thrust per blade", "≈10 % (test)", 100 * mean,
                    rel_band(10.0), "%",
                    "per harmonic: " + ", ".join(f"{100 * x:.3g}" for x in ratios) + " %",
                    _all_converged(list(ps.values()))))
    return rows


def _pct_change(a: float, b: float) -> float:
    return 100.0 * (a / b - 1.0)


def item_v6(r: Runner) -> list[Row]:
    """V6: Froude 900 rpm, 5/rev: aerodynamic coupling raises actuator amplitude by 7.4 %."""
    full = r.predict(**FROUDE_900_6DEG, harmonic=5)
    no_aero = r.predict(**FROUDE_900_6DEG, harmonic=5, coupling="inertial")
    ch = _pct_change(_amp(full), _amp(no_aero))
    return [Row("V6", "Froude 900 rpm, 6° coll., 5/rev",
                "flap amplitude: full vs without aero coupling", "+7.4 % (analysis, Fig. 7)",
                ch, rel_band(7.4), "%",
                f"full {_amp(full):.4g}, inertial-only {_amp(no_aero):.4g} deg; 1st harm. "
                f"{_pct_change(full.flap_amplitude_deg, no_aero.flap_amplitude_deg):+.2f} %",
                full.converged and no_aero.converged)]


def item_v7(r: Runner) -> list[Row]:
    """V7: Froude 900 rpm, 3/rev: inertial coupling +11.5 % (unbalanced), ~0 (mass-balanced)."""
    rows = []
    for balanced in (False, True):
        full = r.predict(**FROUDE_900_6DEG, harmonic=3, mass_balanced=balanced)
        no_in = r.predict(**FROUDE_900_6DEG, harmonic=3, mass_balanced=balanced, coupling="aero")
        ch = _pct_change(_amp(full), _amp(no_in))
        band = Band("max", hi=NEAR_ZERO_PCT) if balanced else rel_band(11.5)
        rows.append(Row("V7", f"Froude 900 rpm, 6° coll., 3/rev, "
                        f"{'mass-balanced' if balanced else 'unbalanced'} flap",
                        "flap amplitude: full vs without inertial coupling",
                        "≈0 (analysis, Fig. 8)" if balanced else "+11.5 % (analysis, Fig. 8)",
                        ch, band, "%",
                        f"full {_amp(full):.4g}, aero-only {_amp(no_in):.4g} deg; 1st harm. "
                        f"{_pct_change(full.flap_amplitude_deg, no_in.flap_amplitude_deg):+.2f} %",
                        full.converged and no_in.converged))
    return rows


def item_v8(r: Runner) -> list[Row]:
    """V8: Froude 900 rpm, 1/rev: pure-lift vs pure-moment root shear ~180 deg apart (Fig. 11)."""
    lift = r.predict(**FROUDE_900_6DEG, harmonic=1, flap_loads="lift")
    moment = r.predict(**FROUDE_900_6DEG, harmonic=1, flap_loads="moment")
    full = r.predict(**FROUDE_900_6DEG, harmonic=1)
    dphi = abs((lift.root_vertical_shear_phase_deg - moment.root_vertical_shear_phase_deg
                + 180.0) % 360.0 - 180.0)
    smaller = min(lift.root_vertical_shear_amplitude_N, moment.root_vertical_shear_amplitude_N)
    ratio = full.root_vertical_shear_amplitude_N / smaller if smaller > 0 else math.inf
    conv = lift.converged and moment.converged and full.converged
    return [
        Row("V8", "Froude 900 rpm, 6° coll., 1/rev", "phase: lift-flap vs moment-flap shear",
            "≈180° out of phase (analysis)", dphi,
            Band("range", lo=180.0 - PHASE_TOL_DEG, hi=180.0), "deg",
            f"lift {lift.root_vertical_shear_phase_deg:+.0f}°, "
            f"moment {moment.root_vertical_shear_phase_deg:+.0f}°", conv),
        Row("V8", "Froude 900 rpm, 6° coll., 1/rev",
            "combined shear / min(lift, moment)", "much smaller than either (analysis)",
            ratio, Band("max", hi=MUCH_SMALLER), "",
            f"lift {lift.root_vertical_shear_amplitude_N:.3g} N, moment "
            f"{moment.root_vertical_shear_amplitude_N:.3g} N, combined "
            f"{full.root_vertical_shear_amplitude_N:.3g} N", conv),
    ]


def item_v9_v10(r: Runner) -> list[Row]:
    """V9/V10: Mach with bearing, 2000 rpm vacuum, 10 Hz +-7.7 deg, 40 Hz +-8.6 deg (test)."""
    rows = []
    for item, hz, target in (("V9", 10.0, 7.7), ("V10", 40.0, 8.6)):
        try:
            p = r.predict(**MACH_2000_VAC, excitation_hz=hz)
        except Exception as exc:
            rows.append(_error_row(item, f"Mach + bearing, 2000 rpm, {hz:g} Hz, vacuum",
                                   "flap amplitude (½ p-p)", f"±{target} deg (test)",
                                   rel_band(target), "deg", exc))
            continue
        rows.append(Row(item, f"Mach + bearing (μ = {p.parameters['mu']:g}), 2000 rpm, "
                        f"{hz:g} Hz, vacuum", "flap amplitude (½ p-p)", f"±{target} deg (test)",
                        _amp(p), rel_band(target), "deg", _flapdetail(p), p.converged))
    return rows


def item_v11(r: Runner) -> list[Row]:
    """V11: Mach with bearing, 2000 rpm, 6 deg, hover, 1-5/rev: +-5 to +-10 deg (analysis)."""
    rows = []
    for n in HARMONICS:
        cond = f"Mach + bearing, 2000 rpm, 6° coll., hover, {n}/rev"
        try:
            p = r.predict(**MACH_2000_HOVER, harmonic=n)
        except Exception as exc:
            rows.append(_error_row("V11", cond, "flap amplitude (½ p-p)",
                                   "±5 to ±10 deg (analysis)", range_band(5.0, 10.0), "deg",
                                   exc))
            continue
        rows.append(Row("V11", cond, "flap amplitude (½ p-p)", "±5 to ±10 deg (analysis)",
                        _amp(p), range_band(5.0, 10.0), "deg", _flapdetail(p), p.converged))
    return rows


def item_v12(r: Runner) -> list[Row]:
    """V12: Mach 2000 rpm hover: optimum linkage arm 80 mil (analysis).

    Declared reading (see READINGS): the arm that best meets the paper's design goal over the
    1-5/rev range, i.e. maximises the smallest half peak-to-peak flap amplitude over 1-5/rev
    (6 deg collective, thrust bearing, 95 V rms 3:1 ac bias), on a 10-mil grid from 40 to 160 mil.
    The optimum of the mean over 1-5/rev and of 4/rev alone are given in the detail.
    """
    amps: dict[int, dict[int, float]] = {}
    conv = True
    failed = []
    for arm in V12_ARMS_MIL:
        per = {}
        for n in HARMONICS:
            try:
                p = r.predict(**MACH_2000_HOVER, harmonic=n, linkage_mil=float(arm))
            except Exception:
                failed.append((arm, n))
                continue
            per[n] = _amp(p)
            conv = conv and p.converged
        if len(per) == len(HARMONICS):
            amps[arm] = per
    worst = {a: min(v.values()) for a, v in amps.items()}
    mean = {a: sum(v.values()) / len(v) for a, v in amps.items()}
    best = max(worst, key=worst.get)
    edge = " (optimum at the edge of the sweep)" if best in (V12_ARMS_MIL[0],
                                                              V12_ARMS_MIL[-1]) else ""
    detail = ("min over 1–5/rev of A(arm) = "
              + ", ".join(f"{a}:{worst[a]:.3g}" for a in sorted(worst)) + " deg" + edge
              + f"; optimum of the mean {max(mean, key=mean.get)} mil, of 4/rev alone "
              + f"{max(amps, key=lambda a: amps[a][V12_HARMONIC])} mil"
              + (f"; failed points {failed}" if failed else ""))
    return [Row("V12", f"Mach + bearing, 2000 rpm, 6° coll., hover, 1–5/rev; "
                f"arm {V12_ARMS_MIL[0]}–{V12_ARMS_MIL[-1]} mil step 10",
                "linkage arm maximising the smallest flap amplitude over 1–5/rev",
                "80 mil (analysis)", float(best), rel_band(80.0), "mil", detail, conv)]


def item_v13(r: Runner) -> list[Row]:
    """V13: Mach, 3:1 ac bias vs pure sine at 95 V rms: about 2x force and stroke (test)."""
    s3 = r.static("mach", ac_bias=3.0)
    s1 = r.static("mach", ac_bias=1.0)
    rows = [
        Row("V13", "Mach 8-layer bender, static, 95 V rms", "block force ratio 3:1 / sine",
            "≈2× (test)", s3.block_force / s1.block_force, rel_band(2.0), "",
            f"{s3.block_force:.3g} vs {s1.block_force:.3g} N"),
        Row("V13", "Mach 8-layer bender, static, 95 V rms", "free stroke ratio 3:1 / sine",
            "≈2× (test)", s3.free_tip_deflection / s1.free_tip_deflection, rel_band(2.0), "",
            f"{s3.free_tip_deflection * 1e3:.3g} vs {s1.free_tip_deflection * 1e3:.3g} mm"),
    ]
    p3 = r.predict(rotor="mach", rpm=0.0, excitation_hz=10.0, environment="vacuum", ac_bias=3.0)
    p1 = r.predict(rotor="mach", rpm=0.0, excitation_hz=10.0, environment="vacuum", ac_bias=1.0)
    rows.append(Row("V13", "Mach, 0 rpm, 10 Hz, vacuum, 95 V rms",
                    "flap amplitude ratio 3:1 / sine", "≈2× (test)", _amp(p3) / _amp(p1),
                    rel_band(2.0), "", f"{_amp(p3):.3g} vs {_amp(p1):.3g} deg",
                    p3.converged and p1.converged))
    return rows


VALIDATION_ITEMS: tuple[Callable[[Runner], list[Row]], ...] = (
    item_v1, item_v2, item_v3, item_v4, item_v5, item_v6, item_v7, item_v8, item_v9_v10,
    item_v11, item_v12, item_v13)


# --------------------------------------------------------------------------------------------
# Calibration items (tuned to; shown for completeness)
# --------------------------------------------------------------------------------------------

def item_c1_c2(r: Runner) -> list[Row]:
    """C1 (Froude 0 rpm 15 Hz +-10 deg) and C2 (900 rpm 15 Hz 0 deg +-4 deg)."""
    p0 = r.predict(rotor="froude", rpm=0.0, excitation_hz=15.0)
    p9 = r.predict(rotor="froude", rpm=900.0, excitation_hz=15.0)
    return [
        Row("C1", "Froude, 0 rpm, 15 Hz, 95 V rms sine, air", "flap amplitude (½ p-p)",
            "≈±10 deg (test)", _amp(p0), rel_band(10.0), "deg", _flapdetail(p0), p0.converged),
        Row("C2", "Froude, 900 rpm, 15 Hz (1/rev), 0° coll.", "flap amplitude (½ p-p)",
            "±4 deg (test)", _amp(p9), rel_band(4.0), "deg", _flapdetail(p9), p9.converged),
    ]


def item_c3(r: Runner) -> list[Row]:
    """C3: Froude 900 rpm 6 deg: steady thrust per blade 6 lb (26.68 N)."""
    p = r.predict(**FROUDE_900_6DEG, harmonic=1)
    return [Row("C3", "Froude, 900 rpm, 6° coll.", "steady thrust per blade",
                "6 lb = 26.7 N (test)", p.steady_thrust_per_blade_N, rel_band(6 * LB_TO_N), "N",
                "", p.converged)]


def item_c4_c5(r: Runner) -> list[Row]:
    """C4 (first torsion 5.4/rev, test) and C5 (second flap near 3/rev, analysis)."""
    rotor = r.rotor("froude")
    omega = rpm_to_rad_s(900.0)
    modes = blade_modes(blade_model(rotor, omega), rotor.analysis.n_flap_modes,
                        rotor.analysis.n_torsion_modes)
    pr = modes.per_rev
    tors = pr[modes.of_kind("torsion")]
    flap = pr[modes.of_kind("flap")]
    return [
        Row("C4", "Froude blade, 900 rpm", "first torsion frequency", "5.4/rev (test)",
            float(tors[0]), rel_band(5.4), "/rev", ""),
        Row("C5", "Froude blade, 900 rpm", "second flap frequency", "near 3/rev (analysis)",
            float(flap[1]), rel_band(3.0), "/rev",
            "flap modes " + ", ".join(f"{x:.3g}" for x in flap) + "/rev"),
    ]


def item_c7_c8_c9(r: Runner) -> list[Row]:
    """C7 (0 rpm +-10 deg), C8 (no significant loss to 900 rpm), C9 (2000 rpm +-3.2 deg)."""
    base = dict(rotor="mach", excitation_hz=10.0, environment="vacuum", bearing=False,
                ac_bias=3.0)
    p0 = r.predict(**base, rpm=0.0)
    p9 = r.predict(**base, rpm=900.0)
    p20 = r.predict(**base, rpm=2000.0)
    return [
        Row("C7", "Mach, no bearing, 0 rpm, 10 Hz, 95 V rms 3:1, vacuum",
            "flap amplitude (½ p-p)", "±10 deg (test)", _amp(p0), rel_band(10.0), "deg",
            _flapdetail(p0), p0.converged),
        Row("C8", "Mach, no bearing, 900 rpm, 10 Hz, vacuum", "flap amplitude / C7",
            "no significant loss (test)", _amp(p9) / _amp(p0),
            Band("min", lo=NO_LOSS_FRACTION), "", f"{_amp(p9):.3g} deg at 900 rpm",
            p9.converged and p0.converged),
        Row("C9", "Mach, no bearing, 2000 rpm, 10 Hz, vacuum", "flap amplitude (½ p-p)",
            "±3.2 deg (test)", _amp(p20), rel_band(3.2), "deg", _flapdetail(p20),
            p20.converged),
    ]


def item_c10(r: Runner) -> list[Row]:
    """C10: 8-layer block force about 2x the 4-layer bender, similar free stroke (95 V sine)."""
    s8 = r.static("mach", ac_bias=1.0)
    s4 = r.static("froude", ac_bias=1.0)
    return [
        Row("C10", "benders static, 95 V rms sine", "block force 8-layer / 4-layer",
            "≈2× (test)", s8.block_force / s4.block_force, rel_band(2.0), "",
            f"{s8.block_force:.3g} vs {s4.block_force:.3g} N"),
        Row("C10", "benders static, 95 V rms sine", "free stroke 8-layer / 4-layer",
            "similar (test)", s8.free_tip_deflection / s4.free_tip_deflection, rel_band(1.0),
            "", f"{s8.free_tip_deflection * 1e3:.3g} vs {s4.free_tip_deflection * 1e3:.3g} mm"),
    ]


CALIBRATION_ITEMS: tuple[Callable[[Runner], list[Row]], ...] = (
    item_c1_c2, item_c3, item_c4_c5, item_c7_c8_c9, item_c10)


# --------------------------------------------------------------------------------------------
# Running and rendering
# --------------------------------------------------------------------------------------------

def _item_id(fn: Callable) -> str:
    doc = (fn.__doc__ or fn.__name__).split(":")[0]
    return doc.split()[0]


def _error_row(item: str, condition: str, quantity: str, paper: str, band: Band, unit: str,
               exc: BaseException) -> Row:
    return Row(item, condition, quantity, paper, None, band, unit,
               error=f"{type(exc).__name__}: {exc}")


def run_items(items: Sequence[Callable[[Runner], list[Row]]], runner: Runner) -> list[Row]:
    """Evaluate items; an item that raises becomes one error row (the run continues)."""
    rows: list[Row] = []
    for fn in items:
        name = _item_id(fn)
        runner.log(f"[{name}] {(fn.__doc__ or '').splitlines()[0]}")
        try:
            new = fn(runner)
        except Exception as exc:  # never crash half-way: record and continue
            runner.log(traceback.format_exc(limit=3))
            new = [_error_row(name, "see item", "see item", "see item", Band("true"), "", exc)]
        for row in new:
            runner.log(f"    {row.item}: {row.quantity} = {_fmt(row.model)} -> {row.verdict}")
        rows.extend(new)
    return rows


def markdown_table(rows: Sequence[Row]) -> str:
    """Rows as a GitHub-markdown table."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for row in rows:
        lines.append("| " + " | ".join(c.replace("|", "\\|") if c and "\\|" not in c else c
                                        for c in row.cells()) + " |")
    return "\n".join(lines)


def summary(rows: Sequence[Row]) -> tuple[int, int, int]:
    """Count rows: (passed, failed, errors)."""
    p = sum(1 for r in rows if r.passed is True)
    f = sum(1 for r in rows if r.passed is False)
    e = sum(1 for r in rows if r.passed is None)
    return p, f, e


def _items_passed(rows: Sequence[Row]) -> tuple[int, int]:
    by_item: dict[str, list[bool | None]] = {}
    for r in rows:
        by_item.setdefault(r.item, []).append(r.passed)
    return sum(1 for v in by_item.values() if all(x is True for x in v)), len(by_item)


def render(validation: Sequence[Row], calibration: Sequence[Row], runner: Runner,
           seconds: float, date: str, notes: str = "") -> str:
    """Render the whole report as markdown."""
    vp, vf, ve = summary(validation)
    cp, cf, ce = summary(calibration)
    vip, vin = _items_passed(validation)
    n_pred = len(runner.records)
    n_nc = sum(1 for x in runner.records if x["converged"] is False)
    n_err = sum(1 for x in runner.records if x["error"])
    unstable = [x for x in runner.records if x.get("stable") is False]
    growth = [x["growth"] for x in runner.records if x.get("growth") is not None
              and x["kwargs"].get("rpm", 0) > 0 and x["kwargs"].get("environment") != "vacuum"]
    slowest = max(runner.records, key=lambda x: x["seconds"], default=None)
    cal10 = sum(1 for r in calibration if r.band.kind == "rel" and r.model is not None
                and not r.error and abs(float(r.model) - r.band.target)
                <= CAL_TOL * abs(r.band.target))
    cal10_rows = [r for r in calibration if r.band.kind == "rel"]
    cal10_fail = [f"{r.item} {r.quantity}" for r in cal10_rows if r.error or r.model is None
                  or abs(float(r.model) - r.band.target) > CAL_TOL * abs(r.band.target)]
    parts = [
        "# Validation of the coupled model against Koratkar & Chopra (2000)",
        "",
        "*Generated by `python docs/scripts/validation.py` — do not edit by hand.*",
        "",
        f"- smartrotor version: `{smartrotor.__version__}`",
        f"- generated: {date}",
        f"- wall-clock time of the script: {seconds:.1f} s; {n_pred} distinct predictions "
        f"({n_nc} not converged, {n_err} raised)"
        + (f"; slowest {slowest['seconds']:.2f} s ({_kw(slowest['kwargs'])})" if slowest
           else ""),
        f"- stability check (a property of the model, not a calibration): {len(unstable)} of "
        f"{n_pred} predicted systems have an unstable eigenvalue or an unstable periodic "
        "solution (`Prediction.stable` is False): "
        + ("; ".join(sorted({_kw(x['kwargs']) for x in unstable})[:6])
           + (" ..." if len(unstable) > 6 else "") if unstable else "none")
        + (f"; largest real part of the eigenvalues in hover {max(growth):+.3g} 1/s" if growth
           else "")
        + " (blade structural damping 1.5 %, literature value; docs/calibration.md).",
        "- source of the paper values: Koratkar & Chopra (2000), AIAA J. 38(7), sec. IV–V, "
        "Figs. 7–11, 14–16, 20, 26–28 (numbers as stated in the text).",
        "- the rotor configurations (`config/rotors/*.yaml`) were calibrated to the C-items "
        "only; nothing was tuned for this report.",
        "",
        "## Summary",
        "",
        f"- validation set: **{vp} of {vp + vf + ve} rows pass** ({vf} fail, {ve} errors); "
        f"{vip} of {vin} items pass in every row.",
        f"- calibration set (tuned to, shown for completeness): {cp} of {cp + cf + ce} rows pass "
        f"({cf} fail, {ce} errors); within ±{CAL_TOL:.0%}: {cal10} of {len(cal10_rows)} "
        "numeric rows" + (f" (outside: {'; '.join(cal10_fail)})" if cal10_fail else "") + ".",
        "",
        "## Acceptance bands (declared before running)",
        "",
        BAND_RATIONALE,
        "",
        "## Readings of the paper's statements",
        "",
        READINGS,
        "",
        "## Validation set (not tuned to)",
        "",
        markdown_table(validation),
        "",
        "## Calibration set: tuned to, shown for completeness",
        "",
        "C6 (ring-down damping 0.2) enters the configuration directly as the actuator modal "
        "damping and is not re-evaluated here.",
        "",
        markdown_table(calibration),
        "",
    ]
    if notes:
        parts += ["## Observations", "", notes.strip(), ""]
    return "\n".join(parts)


#: Hand-written interpretation, kept separate from the generated tables above; re-read it if the
#: model changes.
NOTES = """\
*Interpretation written by hand for smartrotor 0.1.0 after issue 14 (session 8: finite-span flap
loads); it refers to the tables above, which are regenerated on every run. Re-read it when the
model changes.*

**Score.** 24 of 35 validation rows (69 %) lie within the declared bands — below the 80 % aimed at,
and below the 26 (74 %) of the session-7 model (strip-theory flap loads, calibrated with them: μ =
0.05 at the Froude hinge); 20 (57 %) before issue 14. The physics of issue 14 (flap-load
effectiveness, Mach-blended indicial constants, Prandtl–Glauert and apparent mass on the blade
sections, blade damping 1.5 %, the Froude section's polar inertia from a section mass model, and in
session 8 the finite-span flap loads of a vortex lattice, docs/aero.md) and the two readings (V5
per active blade, V12 over 1–5/rev) were fixed before their effect on the V-items was seen, the
calibration items were re-identified afterwards (docs/calibration.md: in session 8 the Froude hinge
friction on C2, chosen over the bender width because the width route makes the rotor flutter), and
no value was fitted to a V-item; the bands are unchanged. All predictions are stable (a check, not
a calibration) and converged; the V12 point at 40 mil and 5/rev refines to 512 elements (its brief
stick at each reversal converges at first order).

**What the finite-span flap loads did, and a warning about the root shears.** The lattice lowers
the flap's hinge moment to 0.55 of strip theory (the flap amplitudes rise: V2 passes at 5.9°,
C2 is re-identified) and its lift to 0.57, and spreads that lift inboard (centre 0.913R instead of
the flap's 0.95R). The Froude root shears at 1–5/rev are dominated by the response of the second
flap mode (3.21/rev), whose shape falls steeply inboard of the tip, so they depend strongly on
where the flap's lift acts: with the lattice's lift lumped at the flap station they are 1.17 /
0.96 / 3.16 / 1.64 / 2.29 N (28 of 35 rows would pass), spread as the lattice gives it (the
model) 1.02 / 0.73 / 2.25 / 1.18 / 1.78 N (24 rows); strip-theory flap loads (the same
configuration otherwise) 2.63 / 1.64 / 4.75 / 2.23 / 2.58 N; the paper's analysis 1.56 /
1.56 / 3.56 / 1.56 / 2.22 N. The paper's analysis is strip theory with the loads at the flap;
the model now predicts less shear than it at every harmonic. Which is right can only be told by
a measurement of the root shear with a well-known second flap mode — and the mode shape near the
tip (tip weights, the mass distribution, both assumed) matters as much as the aerodynamics.

**Unsteady wake physics tried in session 9 (docs/aero.md).** A lift deficiency on the blade
sections' circulatory lift at the drive frequency — Theodorsen's shed wake, or Loewy's returning
wake of the one active blade — lowers the score to 23 and 22 of 35 (switch
`analysis.blade_lift_deficiency`, ablation table below; not on by default, because its
frequency-matched form is exact only at the drive harmonic and would make the stability check
rest on it). Removing the wake lag of the flap's circulatory lift altogether (an upper bound of
the low-aspect-ratio unsteady relief, measured by hand) passes 25. None of these closes the gap.

**The failing rows and why.**

- **V3 1–4/rev (−24 to −53 %), V5 4/rev and 5/rev and the V5 ratio (test, −33 to −56 %).** The
  root shears fall below the paper's analysis and the measured ±0.6 lb: the flap's lift is 0.57
  of strip theory and acts further inboard, where it excites the second flap mode less (above).
  At 1/rev the lift of the blade's twist nearly cancels the flap's (V8: moment-flap 2.96 N
  against lift-flap 3.64 N, combined 1.02 N, 162° apart — V8 passes), so V3 1/rev is a small
  difference of two larger loads. Sensitivity: the chord (assumed 3 in), the elastic axis and
  the lift slope move the root shears by 25–90 %.
- **V4, tip twist (+64 % at 1/rev, +54 % at 5/rev).** The twist scales with 1/GJ; the flap's
  pitching moment keeps 0.88 of strip theory. The paper's 0.11° at 1/rev would need GJ about 1.6
  times the C4 value, i.e. a polar radius of gyration of about 0.32c, outside the 0.22–0.27c of
  the section mass model. Not fitted. A check by hand (session 14) agrees with the model: the
  flap's quarter-chord moment 0.441 N·m per radian of flap (thin-airfoil −0.64/rad, the
  flap station's dynamic pressure 4106 Pa, effectiveness 0.7, lattice factor 0.876), a torsional
  flexibility to the flap station of 0.0924 rad/(N·m) (blade GJ and the cuff spring), hence
  0.178° static and 0.184° with one torsion mode at 1/rev against the model's 0.180°; the flap
  moment is 99.8 % of the torsional load at 1/rev. The tip twist is measured from the hub clamp
  (the cuff adds 3–4 %). With the paper's own strip-theory moment its 0.11° would need 2.7 times
  the torsional stiffness, so the gap lies in GJ and the pitch inertia, not in the load path.
- **V6 (+5.2 % against +7.4 %, band 5.9–8.9 %).** The aerodynamic coupling ΔH is the hinge
  moment of blade motion; it carries the two-dimensional flap-load effectiveness (0.7) and strip
  theory; with thin-airfoil flap loads (the paper's analysis) the effect is larger (ablation
  table). Its coefficients were checked again in session 14 against an independent integration
  of the thin-airfoil pressures (twist −0.01998, twist rate −0.0829, plunge acceleration −0.0365,
  twist acceleration −0.0334, about the elastic axis at a = −0.5: equal). At 5/rev ΔH is small
  because the twist lags the flap by 132° instead of about 180°, which traces back to the
  actuator mode lying on the torsion mode (next item but one). ΔH does not carry the lattice's
  hinge factor 0.555 (the blade's twist acts over the whole span); with it V6 would be about
  +2.9 %, further off.
- **V7, unbalanced flap (−8.4 % against +11.5 %).** The inertial coupling has the opposite sign.
  Decomposed at 3/rev (session 14, by hand and by switching terms off in
  `coupled.inertial_coupling`; the sign of each term re-derived from the flap's displacement
  w − (x_h + ξ)φ − ξδ): the plunge
  path, the flap's static moment times the blade's acceleration at the flap, is nearly cancelled
  by its centrifugal counterpart (r w′/w = 9.66 at the flap against ω²/Ω² = 9), and about 70 % of
  the effect is the twist path j (ω² − Ω²) φ, j the flap's product of inertia about the feathering
  axis. Without that term V7 is −2.4 %; with the accelerations alone −8.9 %; in the paper's
  one-way form (eq. 32, no actuator load on the blade) −7.5 %. So the sign does not come from the
  position of the second flap mode (as an earlier version of this note said) nor from the
  two-way coupling, but from the blade's twist at 3/rev, the quantity V4 finds too large. The
  paper's +11.5 % would need a load of about +0.005 N·m per radian of flap: the plunge at the
  flap in antiphase with δ (about 3 mm/rad) or the twist in phase with it. With the flap
  mass-balanced the coupling has almost no effect, as the paper says (passes).
- **The Froude actuator mode lies on the blade's torsion mode.** The rotating bender–flap mode is
  at 81.3 Hz = 5.42/rev at 900 rpm (the bender's tip stiffness, about 15 kN/m, against the flap's
  inertia through the 54-mil arm, about 74 g at the bender tip), the blade's first torsion mode at
  5.40/rev (C4, calibrated on the blade with the flap held rigid). Coupled, they mix: in vacuum
  4.84/rev (56 % torsion, ζ 0.085) and 6.43/rev (43 % torsion), in hover 5.80/rev (ζ 0.025,
  actuator, torsion and flap bending a third each) and 5.92/rev (ζ 0.32). No GJ in 7.75–13 N·m²
  puts a torsion-dominant coupled mode at 5.4/rev. The paper says the actuator frequencies are
  "much higher than the rotor-blade frequencies"; the model's follow from the paper's flap mass,
  c.g. and arm and the bender identified on C1/C2, and the paper gives no Froude bender frequency
  to check them against. The 5/rev rows (V4, V5, V6) depend on this near-coincidence; what would
  settle it is the measured bender–flap resonance at 900 rpm (the paper's Fig. 15).

**Other observations.**

- **Mach flap amplitudes (V9, V10, V11) agree**, but they are the items closest to the
  calibration: C7 and C9 fix the Mach bender and the no-bearing friction; V9/V10 only swap the
  friction coefficient for the paper's 0.05 and the bearing's contact annulus (vacuum: the
  finite-span loads do not enter). V11 (6.0–8.7°) lies inside the paper's 5–10°.
- **V12**: with the max-min reading over 1–5/rev the optimum is 70 mil (min over harmonics
  6.19°; 60 and 80 mil within 2.5 %), against the paper's 80 mil; the optimum of the mean is
  50 mil and of 4/rev alone 40 mil (detail) — the reading matters, and it is declared with the
  paper's sentence above. The finite-span hinge moment (0.56 of strip theory) lowers the
  external hinge stiffness and with it the matched arm √(k_ext/k_b) (80 mil with strip theory).
- **V13 passes by construction**: the bender model is linear in voltage and the 3:1 waveform has
  exactly twice the peak-to-peak of the pure sine; it checks the drive, not the physics.
- **Amplitude definition matters with friction**: half peak-to-peak (used here, the paper's "±")
  and first-harmonic amplitudes differ by up to 20 % where the flap sticks (C9); the
  configuration is calibrated on half peak-to-peak, like this report.
- **C10 free stroke (0.80, "comparable")** is the one calibration row outside ±10 %: C1, C7 and
  V13 together fix it at 0.74–0.80 (docs/calibration.md).
- **What to measure first** (sensitivity table below): the blade chord and elastic axis of the
  Froude blade, the lift slope, the flap chord ratio and the flap-load effectiveness (a static
  hinge-moment test of the flap in the tunnel — on the blade, so that it includes the finite
  span), then GJ and the Froude hinge friction; the Mach flap items depend mostly on the bender
  (the PZT modulus, the layer lengths) and the effectiveness.
"""


SENSITIVITY_BEGIN, SENSITIVITY_END = "<!-- sensitivity:begin -->", "<!-- sensitivity:end -->"


def keep_sensitivity(text: str, path: Path) -> str:
    """Append the sensitivity tables of the previous report at ``path`` (sensitivity.py's)."""
    try:
        old = path.read_text(encoding="utf-8")
    except OSError:
        return text
    if SENSITIVITY_BEGIN not in old or SENSITIVITY_END not in old:
        return text
    block = SENSITIVITY_BEGIN + old.split(SENSITIVITY_BEGIN, 1)[1].split(SENSITIVITY_END, 1)[0]
    return text.rstrip("\n") + "\n\n" + block + SENSITIVITY_END + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Compute everything and write the report; return 0 (errors are rows, not exit codes)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                    help=f"report path (default {DEFAULT_OUTPUT})")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    runner = Runner()
    validation = run_items(VALIDATION_ITEMS, runner)
    calibration = run_items(CALIBRATION_ITEMS, runner)
    seconds = time.perf_counter() - t0
    notes = NOTES
    date = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    text = render(validation, calibration, runner, seconds, date, notes)
    atomic_write_text(args.output, keep_sensitivity(text, args.output))
    vp, vf, ve = summary(validation)
    print(f"validation: {vp} pass, {vf} fail, {ve} error; wrote {args.output} "
          f"in {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
