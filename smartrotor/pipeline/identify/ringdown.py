"""ζ from bench ring-downs (0 rpm): the moving block, corrected by its own bootstrap bias.

The moving-block ζ of every record that passed, corrected by the estimator's bias found by a
parametric bootstrap at the record's ζ, frequency, noise and length
(:func:`smartrotor.signal.damping.zeta_bootstrap`); the 95 % interval combines the spread over
the repeats with the bootstrap's spread of one estimate (the larger of the two, since three
repeats say little about a variance).  Also the ring-down helpers shared with
:mod:`~smartrotor.pipeline.identify.loaded` (calibrated channels, rotor speed, exclusion).
"""

from __future__ import annotations

import math
import warnings
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy import special

from smartrotor.errors import InputError
from smartrotor.fileio import csv_number
from smartrotor.pipeline.identify.tables import CONFIDENCE, METHODS, point_row, row_flag

#: parametric-bootstrap replicas per ring-down for the bias and spread of the moving block
BOOTSTRAP_REPLICAS = 100


def record_channels(records_dir: Path | None, run_id: str
                     ) -> tuple[np.ndarray, np.ndarray | None, float] | None:
    """Calibrated flap [rad], drive [V] and sample rate of a ring-down's HDF5 record."""
    from smartrotor.records.store import read_record_h5

    if records_dir is None:
        return None
    path = Path(records_dir) / f"{run_id}.h5"
    if not path.is_file():
        return None
    try:
        channels, attrs = read_record_h5(path)
    except OSError as exc:              # truncated, or not HDF5: name it, never a traceback
        raise InputError(f"{path}: not a readable calibrated record ({exc}); delete it and "
                         "run again to remake it") from exc
    if "flap" not in channels or not attrs.get("sample_rate_hz"):
        return None
    drive = channels.get("drive", channels.get("drive_s1"))
    return (np.asarray(channels["flap"][0], dtype=float),
            None if drive is None else np.asarray(drive[0], dtype=float),
            float(attrs["sample_rate_hz"]))


def ringdown_rpm(row: Mapping[str, Any]) -> float:
    """Return the rotor speed of a ring-down row [rpm].

    Measured by its 1/rev pulse where the record has one, else the run sheet's (0 when blank).
    """
    rpm = csv_number(row, "rpm")
    if not rpm:
        return 0.0
    measured = csv_number(row, "measured_rpm")
    return measured if measured is not None and measured > 0 else rpm


def ringdown_exclusion(row: Mapping[str, Any]) -> str:
    """Return why a ring-down row cannot be used ("" if it can)."""
    status = (row.get("status") or "ok").strip()
    if status != "ok":
        return f"record {status}: {row.get('error') or 'no detail'}"
    if row_flag(row, "usable_for_identification") is False:
        return ("flagged unusable for identification: "
                f"{row.get('exclusion_reason') or 'no reason given'}")
    return ""


def identify_zeta(rows: Sequence[Mapping[str, Any]], campaign: str = "",
                  records_dir: str | Path | None = None,
                  n_bootstrap: int = BOOTSTRAP_REPLICAS) -> tuple[dict[str, Any], list[dict]]:
    """ζ of the bender–flap mode from the bench ring-downs (0 rpm rows of ``ringdowns.csv``).

    Each record's moving-block ζ is corrected by the estimator's bias from a parametric
    bootstrap of its calibrated record (``records_dir/<run_id>.h5``; without it the row's own
    bootstrap spread is used and no correction is made, which ``details`` says).  With n
    records, the standard uncertainty of the mean is ``σ_b/√n`` (σ_b: the bootstrap spread of
    one estimate, rms over the records, known from ``n_bootstrap`` replicas: normal quantile),
    unless the spread s of the corrected estimates over the repeats is significantly larger
    (``s²/σ_b² > χ²₀.₉₅(n − 1)/(n − 1)``: the records differ by more than their noise), when
    it is ``s/√n`` with Student's t (n − 1 degrees of freedom).

    Returns
    -------
    row : dict
        The ``zeta`` row of ``identified.csv`` (status ``no_data`` when no bench ring-down
        passed).
    points : list of dict
        One row of ``identification_points.csv`` per bench ring-down.
    """
    records = Path(records_dir) if records_dir is not None else None
    points, used = [], []
    for row in rows:
        if ringdown_rpm(row) > 0:
            continue
        reason = ringdown_exclusion(row)
        z = csv_number(row, "zeta_moving_block")
        if not reason and z is None:
            reason = "no moving-block estimate"
        bias, std, how = 0.0, csv_number(row, "zeta_std_bootstrap"), "row"
        if not reason:
            rec = record_channels(records, str(row.get("run_id")))
            if rec is not None:
                try:
                    b = _bootstrap(rec, n_bootstrap)
                    z, bias, std, how = b.zeta, b.bias, b.std, "record"
                except InputError as exc:
                    reason = f"bootstrap: {exc}"
        points.append(point_row(
            campaign, row, "bench_ringdown", parameter="zeta", used=not reason,
            exclusion=reason, zeta_decay=z, zeta_decay_std=std,
            zeta_model=None if reason or z is None else z - bias,
            frequency_hz=csv_number(row, "frequency_hz")))
        if not reason:
            used.append((z - bias, std if std is not None else math.nan, bias, how))
    out = {"campaign": campaign, "parameter": "zeta", "method": METHODS["bench_ringdown"],
           "n": len(used), "value": math.nan, "ci_low": math.nan, "ci_high": math.nan,
           "identifiable": False, "status": "ok", "reason": "", "details": ""}
    if not used:
        out["status"] = "no_data"
        out["reason"] = ("no bench ring-down (0 rpm) that passed" if points or not rows
                         else "no bench ring-down (0 rpm) in ringdowns.csv")
        return out, points
    zc = np.array([u[0] for u in used])
    sb = np.array([u[1] for u in used])
    n = zc.size
    value = float(zc.mean())
    s_rep = float(zc.std(ddof=1)) if n > 1 else math.nan
    s_boot = float(np.sqrt(np.nanmean(sb**2))) if np.any(np.isfinite(sb)) else math.nan
    out["value"] = value
    if not (math.isfinite(s_rep) or math.isfinite(s_boot)):
        out["status"] = "no_interval"
        out["reason"] = "one ring-down without a bootstrap: no estimate of its uncertainty"
        return out, points
    # the repeats' scatter counts when it is significantly larger than the estimator's own
    # (variation between records beyond the noise: F test at 5 %), else the bootstrap's
    use_t = math.isfinite(s_rep) and (not math.isfinite(s_boot) or (
        s_rep**2 / s_boot**2 > 2 * special.gammaincinv((n - 1) / 2, CONFIDENCE) / (n - 1)))
    spread = s_rep if use_t else s_boot
    u = spread / math.sqrt(n)
    if math.isfinite(s_boot):
        u = math.hypot(u, s_boot / math.sqrt(n_bootstrap * n))   # the bias correction's own
    k = special.stdtrit(n - 1, 0.5 + CONFIDENCE / 2) if use_t else \
        special.ndtri(0.5 + CONFIDENCE / 2)
    out.update(ci_low=value - k * u, ci_high=value + k * u, identifiable=True)
    if not out["ci_low"] > 0.0:
        # a damping ratio is positive: an interval reaching zero means the ring-downs do not fix
        # it (ring-downs that do not decay are refused by the ingest)
        out.update(identifiable=False, status="not_identifiable",
                   reason=(f"the 95 % interval [{out['ci_low']:.3g}, {out['ci_high']:.3g}] "
                           "reaches zeta <= 0: the ring-downs "
                           f"({', '.join(f'{z:.3g}' for z in zc)}) do not fix a positive "
                           "damping ratio"))
    biases = [u_[2] for u_ in used]
    corrected = all(u_[3] == "record" for u_ in used)
    out["details"] = (
        f"moving block on {n} ring-down(s), each corrected by its parametric-bootstrap bias "
        f"({n_bootstrap} replicas; mean bias {np.mean(biases):+.2g}); spread over repeats "
        f"{s_rep:.2g}, bootstrap spread of one estimate {s_boot:.2g}; "
        f"{'Student t' if use_t else 'normal'} 95 %" if corrected else
        f"moving block on {n} ring-down(s) (no calibrated record: no bias correction, the "
        f"rows' bootstrap spread {s_boot:.2g}); spread over repeats {s_rep:.2g}")
    cross = [csv_number(r, "zeta_cross_check") for r in rows if ringdown_rpm(r) == 0
             and not ringdown_exclusion(r)]
    cross = [c for c in cross if c is not None]
    if cross:
        out["details"] += f"; matrix-pencil cross-check mean {np.mean(cross):.4g}"
    return out, points


def _bootstrap(rec: tuple[np.ndarray, np.ndarray | None, float], n: int):
    """Run the parametric bootstrap of one record, seeded by its own samples.

    The seed is a checksum of the calibrated flap samples: the same record gives the same
    replicas whatever its run_id, its row in the run sheet or the other rows (the row's index
    was the seed, so reordering the run sheet moved ζ in its fourth digit).
    """
    from smartrotor.signal.damping import zeta_bootstrap

    flap, drive, fs = rec
    seed = zlib.crc32(np.ascontiguousarray(flap, dtype=float).tobytes())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return zeta_bootstrap(flap, fs, drive, n=n, seed=seed)
