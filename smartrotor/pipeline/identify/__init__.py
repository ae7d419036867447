"""Identification of the actuator damping ratio ζ and the hinge friction coefficient μ.

One campaign at a time (:func:`identify_campaign`, writing ``identified.csv`` and
``identification_points.csv`` in the campaign's processed folder), gathered into
``identified_parameters.csv`` by :func:`gather_identified`.  The identification reads the
campaign's measurements only (``test_points.csv``, ``ringdowns.csv``, the calibrated ring-down
records) and never the predictions, which use its result: the workflow stays acyclic.

- **ζ, bench ring-downs** (0 rpm, ``ringdowns.csv``): the moving-block ζ of every record that
  passed, corrected by the estimator's own bias found by a parametric bootstrap at the record's
  ζ, frequency, noise and length (:func:`smartrotor.signal.damping.zeta_bootstrap`); the 95 %
  interval combines the spread over the repeats with the bootstrap's spread of one estimate
  (the larger of the two, since three repeats say little about a variance).
- **μ, forced responses** (``test_points.csv``, rpm > 0): the coefficient that makes the coupled
  model's first-harmonic flap amplitude match the measured ones (relative residuals), fitted by
  Gauss–Newton in ln μ with the slope ∂A/∂μ of every point (:func:`amplitude_and_slope`):
  a coarse time mesh first, then the mesh the prediction itself uses.  The 95 % interval is the
  profile likelihood's (F test on the residual sum of squares, the noise estimated from the
  residuals); where the profile does not close within :data:`MU_RANGE` the parameter is
  reported as not identifiable.  Points where ``|d ln A / d ln μ|`` is below
  :data:`SENSITIVITY_THRESHOLD` carry no information on μ and are left out (and listed).
- **ζ and μ, loaded ring-downs** (rpm > 0): viscous and Coulomb decay separated on one record by
  :func:`smartrotor.signal.damping.coulomb_waveform_fit`; the dead band ``Δ = F_c/k`` gives the
  friction moment ``|h_f| = Δ I ω_n²`` with the flap mode's inertia ``I = 1/r_δ²`` from the
  model, and μ follows from the hinge normal force of eq. 27.

Points with and without the thrust bearing identify ``mu_bearing`` and ``mu_no_bearing``
separately.  Every outcome is a row: a group with no usable point, only insensitive points, a
fit at the end of the range or a ring-down with too few cycles is reported with its status and
reason, never dropped.

Modules: :mod:`~smartrotor.pipeline.identify.forced` (μ from forced responses),
:mod:`~smartrotor.pipeline.identify.ringdown` (ζ from bench ring-downs),
:mod:`~smartrotor.pipeline.identify.loaded` (ζ and μ from loaded ring-downs),
:mod:`~smartrotor.pipeline.identify.campaign` (one campaign, the gathered table, the identified
rotor) and :mod:`~smartrotor.pipeline.identify.tables` (columns and names of the outputs).
"""

from smartrotor.pipeline.identified import identified_rotor, identified_values
from smartrotor.pipeline.identify.campaign import (
    failed_row,
    gather_identified,
    identify_all,
    identify_campaign,
    write_identified,
    write_identified_rotor,
)
from smartrotor.pipeline.identify.forced import (
    MU_RANGE,
    SENSITIVITY_THRESHOLD,
    FlapResponse,
    MuFit,
    TestPoint,
    amplitude_and_slope,
    fit_mu,
    group_points,
    identify_mu,
    select_points,
)
from smartrotor.pipeline.identify.loaded import (
    LoadedRingdown,
    analyse_loaded_ringdown,
    identify_loaded_ringdowns,
)
from smartrotor.pipeline.identify.ringdown import identify_zeta
from smartrotor.pipeline.identify.tables import (
    COLUMNS,
    CONFIDENCE,
    IDENTIFIED_FILE,
    METHODS,
    POINT_COLUMNS,
    POINTS_FILE,
)

__all__ = [
    "COLUMNS", "CONFIDENCE", "IDENTIFIED_FILE", "METHODS", "MU_RANGE", "POINT_COLUMNS",
    "POINTS_FILE", "SENSITIVITY_THRESHOLD", "FlapResponse", "LoadedRingdown", "MuFit",
    "TestPoint", "amplitude_and_slope", "analyse_loaded_ringdown", "failed_row", "fit_mu",
    "gather_identified", "group_points", "identified_rotor", "identified_values",
    "identify_all", "identify_campaign", "identify_loaded_ringdowns", "identify_mu",
    "identify_zeta", "select_points", "write_identified", "write_identified_rotor",
]
