"""Damping and frequency of a single mode from a free decay (ring-down) record.

Methods (see ``docs/measurement.md`` for the derivations and the verification):

- :func:`moving_block` — the moving-block method (Hammond & Doggett 1975; Bousman & Winkler 1981):
  exact-frequency block transforms, log-magnitude slope, block length and fit window chosen
  automatically, the fit ending before the noise floor, the 2ω ripple removed by a model.
- :func:`matrix_pencil` — an independent cross-check (Hua & Sarkar 1990), a pole pair + DC.
- :func:`coulomb_envelope_fit` — viscous + Coulomb decay of the peak envelope,
  ``A(t) = (A₀ + b/s) e^{−st} − b/s``, ``s = ζω_n``, ``b = 2F_cω_n/(πk)`` (averaging of
  ``dA/dt = −ζω_n A − b``), which separates ζ from a friction moment.
- :func:`ringdown` — the whole analysis of one record: free-decay window, the three fits and a
  parametric-bootstrap uncertainty of the moving-block ζ.

Uncertainty is never taken from the regression standard error of the moving-block line (the
overlapping blocks are correlated); see :func:`zeta_scatter` for repeated records.

Modules: :mod:`~smartrotor.signal.damping.window` (the free-decay window),
:mod:`~smartrotor.signal.damping.blocks` (the moving block),
:mod:`~smartrotor.signal.damping.pencil` (the matrix pencil),
:mod:`~smartrotor.signal.damping.coulomb` (viscous + Coulomb decay) and
:mod:`~smartrotor.signal.damping.analysis` (one record, the bootstrap, repeated records).
"""

from smartrotor.signal.damping.analysis import (
    MIN_DECAY,
    RingdownResult,
    ZetaBootstrap,
    damped_cosine_frequency,
    ringdown,
    zeta_bootstrap,
    zeta_scatter,
)
from smartrotor.signal.damping.blocks import (
    PRECISION_FLOOR,
    SNR_END,
    MovingBlockResult,
    moving_block,
)
from smartrotor.signal.damping.coulomb import (
    CoulombFit,
    coulomb_decay,
    coulomb_envelope_fit,
    coulomb_waveform_fit,
    half_cycle_peaks,
)
from smartrotor.signal.damping.pencil import PencilResult, matrix_pencil
from smartrotor.signal.damping.window import (
    DecayWindow,
    free_decay_window,
    noise_level,
    zero_crossing_frequency,
)

__all__ = [
    "MIN_DECAY", "PRECISION_FLOOR", "SNR_END", "CoulombFit", "DecayWindow", "MovingBlockResult",
    "PencilResult", "RingdownResult", "ZetaBootstrap", "coulomb_decay", "coulomb_envelope_fit",
    "coulomb_waveform_fit", "damped_cosine_frequency", "free_decay_window", "half_cycle_peaks",
    "matrix_pencil", "moving_block", "noise_level", "ringdown", "zero_crossing_frequency",
    "zeta_bootstrap", "zeta_scatter",
]
