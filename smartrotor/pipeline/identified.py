"""Which identified value of ζ and μ the model uses: one rule for every table and figure.

``identified.csv`` may hold several rows per parameter (ζ from the bench and from the loaded
ring-downs, μ from the forced responses and from the loaded ring-downs); of those that are
``ok`` and identifiable the one with the narrowest 95 % interval is used
(docs/identification.md).  The predictions' identified columns and the report's identified
model curves are both made with :func:`identified_rotor`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from smartrotor.config import Rotor
from smartrotor.fileio import csv_number
from smartrotor.units import yes_no

#: identified parameter -> the rotor-file key it replaces
MODEL_KEYS = {"zeta": "damping.actuator_modal_damping",
              "mu_no_bearing": "friction.mu_no_bearing", "mu_bearing": "friction.mu_bearing"}


def identified_values(rows: Iterable[Mapping[str, Any]],
                      campaign: str | None = None) -> dict[str, dict[str, Any]]:
    """Return the identified value of each parameter the model uses (rows of ``identified.csv``).

    Per parameter, of the rows that are ``ok`` and identifiable, the one with the narrowest
    95 % interval (e.g. μ from the forced responses or from the loaded ring-downs, ζ from the
    bench or the loaded ring-downs).

    Parameters
    ----------
    rows : iterable of mapping
        Rows of ``identified.csv``, or of ``identified_parameters.csv`` with ``campaign``.
    campaign : str, optional
        Keep only the rows of this campaign (rows that name none are kept).

    Returns
    -------
    dict
        ``parameter -> row`` (value, interval and method as numbers and text).
    """
    table: dict[tuple[str, str], Mapping[str, Any]] = {}
    for r in rows:
        if campaign is not None and r.get("campaign") not in (None, "", campaign):
            continue
        ok = str(r.get("status")) == "ok" and yes_no(r.get("identifiable")) is True
        if ok and csv_number(r, "value") is not None:
            table[(str(r.get("parameter")), str(r.get("method")))] = r
    out = {}
    for parameter in MODEL_KEYS:
        found = [r for (p, _), r in table.items() if p == parameter]
        if not found:
            continue

        def width(r: Mapping[str, Any]) -> float:
            lo_, hi_ = csv_number(r, "ci_low"), csv_number(r, "ci_high")
            return hi_ - lo_ if lo_ is not None and hi_ is not None else math.inf

        r = min(found, key=width)
        out[parameter] = {"value": csv_number(r, "value"), "ci_low": csv_number(r, "ci_low"),
                          "ci_high": csv_number(r, "ci_high"), "method": str(r.get("method")),
                          "campaign": r.get("campaign")}
    return out


def identified_rotor(rotor: Rotor, rows: Iterable[Mapping[str, Any]],
                     campaign: str | None = None) -> tuple[Rotor, dict]:
    """Return the rotor with the identified ζ and μ (the others as configured).

    The one rule for "the identified model": the predictions' identified columns and the
    report's identified curves both come from here.

    Parameters
    ----------
    rotor : Rotor
        The campaign's configured rotor.
    rows : iterable of mapping
        Rows of ``identified.csv`` (see :func:`identified_values`).
    campaign : str, optional
        Keep only the rows of this campaign.

    Returns
    -------
    rotor : Rotor
    values : dict
        :func:`identified_values` (empty: nothing identified, ``rotor`` unchanged).
    """
    values = identified_values(rows, campaign)
    changes = {MODEL_KEYS[k]: v["value"] for k, v in values.items()}
    return (rotor.with_values(**changes) if changes else rotor), values


__all__ = ["MODEL_KEYS", "identified_rotor", "identified_values"]
