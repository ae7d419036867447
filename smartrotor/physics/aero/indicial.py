r"""Indicial (Hariharan-Leishman type) aerodynamics of a flapped airfoil in subsonic flow.

Loads caused by trailing-edge flap motion ``delta(t)`` on a 2-D section at Mach ``M``: lift
coefficient ``c_l`` (per ``0.5 rho V^2 c``, positive up), quarter-chord pitching moment ``c_m``
(per ``0.5 rho V^2 c^2``, positive nose up) and hinge moment ``c_h`` (per ``0.5 rho V^2 c^2``,
positive in the sense of ``delta``; ``delta`` positive trailing edge down). Reduced time
``s = 2 V t / c`` [semichords], reduced flap rate ``q = delta_dot c / V``.

The model (derivation in docs/aero.md) is the sum of three parts for each output ``j``:

1. **Circulatory**, through the lift deficiency (Wagner-type) indicial function
   ``phi_c(s) = 1 - A1 exp(-b1 beta^2 s) - A2 exp(-b2 beta^2 s)`` acting on the quasi-steady
   flap angle ``alpha_qs = F10 delta / pi + F11 q / (4 pi)`` (Leishman 1994, eq. 5):
   ``c_l^c = (2 pi / beta) alpha_eff``, ``c_h^c = -(F12 / 4 pi) c_l^c``, ``c_m^c = 0`` (the
   circulatory lift acts at the quarter chord). The paper's eqs. (3)-(4) and (10)-(11) are these
   recursions (``alpha_eff = alpha_qs - X1 - X2``).
2. **Noncirculatory, piston-theory impulses** (paper eqs. 5-7 and 12-14): a step in ``delta``
   gives ``P_j exp(-s / T_j,delta)``, a step in ``q`` gives ``P_qj exp(-s / T_j,q)``, with the
   exact ``s = 0+`` values of linear piston theory,
   ``P_l = 2(1-e)/M``, ``P_m = -(1-e)(2+e)/(2M)``, ``P_h = -(1-e)^2/(2M)``,
   ``P_ql = (1-e)^2/(2M)``, ``P_qm = -[(1-e)^3/3 + (e+1/2)(1-e)^2/2]/(2M)``,
   ``P_qh = -(1-e)^3/(6M)``.
3. **Noncirculatory quasi-steady (camber) loads** ``S_j`` of Theodorsen's theory, which are not
   lagged by the wake: ``S_l = 0``, ``S_m = -(F4 + F10)/2``, ``S_h = -(F5 - F4 F10)/(2 pi)``;
   in compressible flow they build up from zero over one acoustic transit time
   ``T_S = c / a`` (``2M`` in reduced time): ``(S_j / beta)(1 - exp(-s / T_S))``.

The time constants ``T_j,delta`` and ``T_j,q`` (the paper's ``T_H delta``, which are not
published in accessible form) are *derived* so that the low-frequency expansion of the model
equals Theodorsen's noncirculatory terms: the coefficient of ``d delta/ds`` is
``N1_j / beta`` (Prandtl-Glauert scaling of the quasi-steady rate loads) and that of
``d^2 delta/ds^2`` is ``N2_j`` (apparent mass), with ``N1 = (-F4, -(F1 - F8 - (e+1/2)F4 +
F11/2)/2, F4 F11/(4 pi))`` and ``N2 = (-F1, (F7 + (e+1/2)F1)/2, F3/(2 pi))``. As ``M -> 0`` the
impulses shrink (``T ~ M``) to Theodorsen's apparent-mass terms; at ``s = 0+`` the response is
exactly piston theory; as ``s -> infinity`` it is the Prandtl-Glauert steady value.

Everything is a bank of independent first-order filters, so the model is given both as
recursions in the time domain (:func:`indicial_response`) and as a state-space model in physical
time (:func:`flap_state_space`). Optionally (``noncirculatory="apparent_mass"``) the
noncirculatory part is replaced by Theodorsen's exact incompressible terms, carried as direct
feedthrough of ``delta``, ``delta_dot``, ``delta_ddot``.

References
----------
Leishman, J. G., "Unsteady lift of a flapped airfoil by indicial concepts", J. Aircraft 31(2),
1994. Hariharan, N., Leishman, J. G., "Unsteady aerodynamics of a flapped airfoil in subsonic
flow by indicial concepts", J. Aircraft 33(5), 1996. Koratkar, N. A., Chopra, I., J. Aircraft
2000, section III.A, eqs. (1)-(14). Theodorsen, T., NACA Report 496, 1935.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from smartrotor.errors import InputError
from smartrotor.physics.aero.theodorsen import flap_constants, hinge_position

__all__ = [
    "IndicialConstants",
    "BLEND_MACH",
    "COMPRESSIBLE",
    "INCOMPRESSIBLE",
    "INDICIAL_SETS",
    "FlapIndicialModel",
    "HARIHARAN_LEISHMAN",
    "StateSpace",
    "IndicialResponse",
    "MACH_BLENDED",
    "PaperHingeLag",
    "paper_hinge_lag",
    "compressible_weight",
    "mach_blended_constants",
    "resolve_constants",
    "flap_indicial_model",
    "flap_state_space",
    "frequency_response",
    "flap_frequency_response",
    "harmonic_coefficients",
    "indicial_response",
    "load_scaling",
    "simulate",
]

OUTPUTS = ("lift", "moment", "hinge")
Noncirculatory = Literal["indicial", "apparent_mass"]


@dataclass(frozen=True)
class IndicialConstants:
    """Circulatory indicial constants of the flapped section.

    The wake (lift deficiency) function is ``phi_c(s) = 1 - A1 e^{-b1 beta^2 s} -
    A2 e^{-b2 beta^2 s}``; its initial value ``1 - A1 - A2`` is built up over one acoustic transit
    time (so that ``s = 0+`` is piston theory).  A fraction ``A3`` of the non-wake quasi-steady
    (camber) moment and hinge moment is lagged by ``1 - e^{-b3 beta^2 s}`` (the paper's eqs. 2-4,
    Hariharan & Leishman's moment); the rest is established over the acoustic transit time.

    Attributes
    ----------
    name : str
        Label.
    A1, A2 : float
        Amplitudes of the wake function [-].
    b1, b2 : float
        Exponents [1/semichord of travel].
    A3 : float
        Lagged fraction of the camber loads [-], in [0, 1].
    b3 : float
        Exponent of the camber lag [1/semichord of travel].
    """

    name: str
    A1: float
    A2: float
    b1: float
    b2: float
    A3: float = 0.0
    b3: float = 0.1393


#: Compressible set (Beddoes 1984, Leishman 1988; the OpenFAST unsteady-aero defaults); camber
#: loads established over the acoustic transit time.
COMPRESSIBLE = IndicialConstants("compressible", A1=0.3, A2=0.7, b1=0.14, b2=0.53, A3=0.0)
#: The compressible set with the whole camber moment and hinge moment lagged by one exponential
#: (A3 = 1, b3 = 0.1393), as Hariharan & Leishman (1996, eqs. 49-51) write the flap moment; an
#: ablation only (docs/aero.md: not the default).
HARIHARAN_LEISHMAN = IndicialConstants("hariharan-leishman", A1=0.3, A2=0.7, b1=0.14, b2=0.53,
                                       A3=1.0)  # fmt: skip
#: R. T. Jones' approximation of Wagner's function (incompressible); camber loads unlagged
#: (Theodorsen).
INCOMPRESSIBLE = IndicialConstants("incompressible", A1=0.165, A2=0.335, b1=0.0455, b2=0.3,
                                   A3=0.0)  # fmt: skip
#: Mach numbers between which :func:`mach_blended_constants` passes from the incompressible to
#: the compressible set: Theodorsen is the reference below 0.1 (beta within 0.5 % of 1), the
#: compressible set was validated against exact linear theory from M = 0.5 (Leishman 1988).
BLEND_MACH = (0.1, 0.5)
#: Name of the Mach-dependent set (the default of the model).
MACH_BLENDED = "mach-blended"
_NAMED = {c.name: c for c in (COMPRESSIBLE, INCOMPRESSIBLE, HARIHARAN_LEISHMAN)}
#: Names accepted wherever a set of constants is given by name.
INDICIAL_SETS = (MACH_BLENDED, *_NAMED)
ConstantsArg = IndicialConstants | str


def compressible_weight(mach: float, bounds: tuple[float, float] = BLEND_MACH) -> float:
    """Weight ``w`` of the compressible set in :func:`mach_blended_constants` [-].

    ``w = 3x^2 - 2x^3`` (continuous with continuous slope) with ``x`` the position of ``mach``
    between ``bounds`` (clipped to [0, 1]).

    Parameters
    ----------
    mach : float
        Mach number [-].
    bounds : tuple of float
        Mach numbers where the weight leaves 0 and reaches 1 (default :data:`BLEND_MACH`).

    Returns
    -------
    float
        ``w`` in [0, 1].
    """
    lo, hi = bounds
    x = min(max((float(mach) - lo) / (hi - lo), 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def mach_blended_constants(mach: float) -> IndicialConstants:
    """Indicial constants at a Mach number: Jones' set below 0.1, the compressible set above 0.5.

    Every constant is interpolated with :func:`compressible_weight`, so the model is continuous
    in the Mach number and equals :data:`INCOMPRESSIBLE` (Theodorsen) at low and
    :data:`COMPRESSIBLE` at high Mach numbers (docs/aero.md).

    Parameters
    ----------
    mach : float
        Mach number [-].

    Returns
    -------
    IndicialConstants
    """
    w = compressible_weight(mach)
    lo, hi = INCOMPRESSIBLE, COMPRESSIBLE

    def mix(name: str) -> float:
        return (1.0 - w) * getattr(lo, name) + w * getattr(hi, name)

    return IndicialConstants(f"{MACH_BLENDED} (w = {w:.3f})", A1=mix("A1"), A2=mix("A2"),
                             b1=mix("b1"), b2=mix("b2"), A3=mix("A3"), b3=mix("b3"))


def resolve_constants(constants: ConstantsArg, mach: float) -> IndicialConstants:
    """Return the constants to use at a Mach number.

    Parameters
    ----------
    constants : IndicialConstants or str
        A set, or one of :data:`INDICIAL_SETS` (``"mach-blended"`` is evaluated at ``mach``).
    mach : float
        Mach number [-].

    Returns
    -------
    IndicialConstants

    Raises
    ------
    InputError
        For an unknown name or constants out of range.
    """
    if isinstance(constants, IndicialConstants):
        c = constants
    elif constants == MACH_BLENDED:
        c = mach_blended_constants(mach)
    elif constants in _NAMED:
        c = _NAMED[constants]
    else:
        raise InputError("constants must be an IndicialConstants or one of "
                         f"{', '.join(INDICIAL_SETS)}, got {constants!r}")
    values = (c.A1, c.A2, c.b1, c.b2, c.A3, c.b3)
    if not all(np.isfinite(v) for v in values) or min(c.A1, c.A2, c.b1, c.b2, c.b3) <= 0 \
            or c.A1 + c.A2 > 1.0 or not 0.0 <= c.A3 <= 1.0:
        raise InputError(f"indicial constants out of range (A_i, b_i > 0, A1 + A2 <= 1, "
                         f"0 <= A3 <= 1): {c}")
    return c


@dataclass(frozen=True)
class FlapIndicialModel:
    """Coefficients of the indicial flap model in reduced time (order: lift, moment, hinge).

    Attributes
    ----------
    mach : float
        Mach number [-].
    e : float
        Hinge position [semichords aft of mid-chord].
    beta : float
        Prandtl-Glauert factor [-].
    constants : IndicialConstants
        Circulatory indicial constants used at this Mach number.
    alpha_qs : numpy.ndarray
        Gains ``(F10/pi, F11/(4 pi))`` of ``alpha_qs`` on ``(delta, q)``.
    circulatory_gain : numpy.ndarray
        ``c_j^c / alpha_eff`` (includes 1/beta) [1/rad].
    piston : numpy.ndarray
        ``P_j``, step-in-delta initial values [1/rad].
    t_delta : numpy.ndarray
        ``T_j,delta`` [semichords].
    piston_rate : numpy.ndarray
        ``P_qj``, step-in-q initial values [-].
    t_rate : numpy.ndarray
        ``T_j,q`` [semichords].
    camber : numpy.ndarray
        ``S_j / beta``, steady noncirculatory (camber) loads [1/rad].
    t_camber : float
        ``T_S``, the acoustic transit time [semichords].
    n1, n2 : numpy.ndarray
        Theodorsen's incompressible noncirculatory rate and acceleration coefficients.
    """

    mach: float
    e: float
    beta: float
    constants: IndicialConstants
    alpha_qs: np.ndarray
    circulatory_gain: np.ndarray
    piston: np.ndarray
    t_delta: np.ndarray
    piston_rate: np.ndarray
    t_rate: np.ndarray
    camber: np.ndarray
    t_camber: float
    n1: np.ndarray
    n2: np.ndarray

    @property
    def wake_jump(self) -> float:
        """Initial value ``1 - A1 - A2`` of the wake function, built up over ``T_S`` [-]."""
        return 1.0 - self.constants.A1 - self.constants.A2


def _check_mach(mach: float) -> float:
    M = float(mach)
    if not np.isfinite(M) or not 0.0 < M < 1.0:
        raise InputError(f"mach must lie in (0, 1) (subsonic, nonzero), got {mach!r}")
    return M


def _check_positive(name: str, value: float) -> float:
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise InputError(f"{name} must be a positive finite number, got {value!r}")
    return v


def flap_indicial_model(
    mach: float, flap_chord_ratio: float, constants: ConstantsArg = MACH_BLENDED
) -> FlapIndicialModel:
    """Derive the reduced-time coefficients of the indicial flap model.

    Parameters
    ----------
    mach : float
        Free-stream Mach number [-], in (0, 1).
    flap_chord_ratio : float
        Flap chord / chord ``E`` [-], in (0, 1).
    constants : IndicialConstants or str, optional
        Circulatory indicial constants: ``"mach-blended"`` (default,
        :func:`mach_blended_constants`), ``"compressible"``, ``"incompressible"`` or a set.

    Returns
    -------
    FlapIndicialModel
    """
    M = _check_mach(mach)
    e = hinge_position(flap_chord_ratio)
    cst = resolve_constants(constants, M)
    F = flap_constants(e, -0.5)
    beta = np.sqrt(1.0 - M * M)
    f = 1.0 - e
    # piston theory (s = 0+), per rad of delta and per unit q = delta_dot c / V
    piston = np.array([2.0 * f, -f * (2.0 + e) / 2.0, -f * f / 2.0]) / M
    piston_rate = np.array([f * f / 2.0, -(f**3 / 3.0 + (e + 0.5) * f * f / 2.0) / 2.0,
                            -f**3 / 6.0]) / M  # fmt: skip
    # Theodorsen's noncirculatory terms: steady camber S, d/ds coefficient N1, d2/ds2 N2
    S = np.array([0.0, -(F.F4 + F.F10) / 2.0, -(F.F5 - F.F4 * F.F10) / (2.0 * np.pi)])
    n1 = np.array([
        -F.F4,
        -(F.F1 - F.F8 - (e + 0.5) * F.F4 + 0.5 * F.F11) / 2.0,
        F.F4 * F.F11 / (4.0 * np.pi),
    ])  # fmt: skip
    n2 = np.array([-F.F1, (F.F7 + (e + 0.5) * F.F1) / 2.0, F.F3 / (2.0 * np.pi)])
    t_camber = 2.0 * M  # c / a_sound in semichords travelled
    circulatory_gain = np.array([2.0 * np.pi, 0.0, -F.F12 / 2.0]) / beta
    alpha_qs = np.array([F.F10 / np.pi, F.F11 / (4.0 * np.pi)])
    jump = 1.0 - cst.A1 - cst.A2
    # d/ds coefficient of a delta step equals Theodorsen's N1 / beta: the impulse area P T makes
    # up for the acoustic build-up of the unlagged camber load and of the wake function's
    # initial value (both vanish with M); the wake lag and the camber lag A3 are the modelled
    # physics and are not compensated (docs/aero.md)
    t_delta = ((n1 + (1.0 - cst.A3) * S * t_camber) / beta
               + circulatory_gain * jump * alpha_qs[0] * t_camber) / piston  # fmt: skip
    # d2/ds2 coefficient of the rate impulse: 2 P_q T_q = N2 (apparent mass). The O(M) second-
    # order contributions of the other terms are not compensated: doing so makes T_q grow
    # without bound as M -> 1 (see docs/aero.md).
    t_rate = n2 / (2.0 * piston_rate)
    if np.any(t_delta <= 0) or np.any(t_rate <= 0):
        raise InputError(
            f"no positive noncirculatory time constants at mach={M}, flap_chord_ratio="
            f"{flap_chord_ratio}: the model is not valid there"
        )
    return FlapIndicialModel(
        mach=M, e=e, beta=beta, constants=cst, alpha_qs=alpha_qs,
        circulatory_gain=circulatory_gain, piston=piston, t_delta=t_delta,
        piston_rate=piston_rate, t_rate=t_rate, camber=S / beta, t_camber=t_camber,
        n1=n1, n2=n2,
    )  # fmt: skip


@dataclass(frozen=True)
class PaperHingeLag:
    """The paper's single-exponential hinge-moment lag (eqs. 2-4 and 9-11), derived.

    ``C_H^c = -(F5 - F4 F10 + F12 F10)/(2 pi beta) (delta - X5)
    - F11 (F12 - F4)/(8 pi beta) (q - X6)`` with ``q = delta_dot c / V`` (the paper's eq. 9
    prints 4 pi: its rate is per ``delta_dot b / V``, see docs/aero.md) and
    ``X^n = X^(n-1) e^{-b3 beta^2 Delta s} + A3 Delta u``.

    Attributes
    ----------
    A3 : float
        Lagged fraction of the quasi-steady hinge moment of ``delta`` (eq. 4) [-].
    A3_rate : float
        The same for the rate term (eq. 11; the paper uses ``A3`` for both) [-].
    b3 : float
        Exponent [1/semichord of travel] (multiplied by beta^2 as in eq. 4).
    hinge_delta, hinge_rate : float
        Quasi-steady incompressible coefficients of ``delta`` and ``q`` (the numerators of
        eqs. 2 and 9) [-].
    """

    A3: float
    A3_rate: float
    b3: float
    hinge_delta: float
    hinge_rate: float


def paper_hinge_lag(flap_chord_ratio: float, constants: IndicialConstants) -> PaperHingeLag:
    """Derive the paper's single-exponential hinge lag (A3, b3) from the lift deficiency.

    The circulatory hinge moment is exactly ``-(F12/4 pi)`` times the circulatory lift, so only
    its wake part, the fraction ``f_w`` of the quasi-steady hinge moment, is lagged by the lift
    deficiency function ``phi_c``; the camber part is established within one acoustic transit.
    The single exponential of eqs. 2-4 that has the same deficit after the acoustic transient
    and the same area (first moment, i.e. the same low-frequency phase) is
    ``A3 = f_w (A1 + A2)``, ``b3 = (A1 + A2)/(A1/b1 + A2/b2)`` (docs/aero.md).

    Parameters
    ----------
    flap_chord_ratio : float
        Flap chord / chord [-].
    constants : IndicialConstants
        Lift deficiency constants (e.g. :func:`mach_blended_constants` at the flap's Mach).

    Returns
    -------
    PaperHingeLag
    """
    e = hinge_position(flap_chord_ratio)
    F = flap_constants(e, -0.5)
    wake_d = -F.F10 * F.F12 / (2.0 * np.pi)
    total_d = -(F.F5 - F.F4 * F.F10 + F.F12 * F.F10) / (2.0 * np.pi)
    wake_q = -F.F11 * F.F12 / (8.0 * np.pi)
    total_q = -F.F11 * (F.F12 - F.F4) / (8.0 * np.pi)
    a = constants.A1 + constants.A2
    b3 = a / (constants.A1 / constants.b1 + constants.A2 / constants.b2)
    return PaperHingeLag(A3=float(wake_d / total_d * a), A3_rate=float(wake_q / total_q * a),
                         b3=float(b3), hinge_delta=float(total_d), hinge_rate=float(total_q))


#: names of the reduced-time filters of :func:`_reduced_filters`, in order
def _filter_names(keep: np.ndarray) -> list[str]:
    names = ["z1 (wake)", "z2 (wake)", "wake initial value"]
    names += [f"piston delta {o}" for o in OUTPUTS] + ["camber", "camber lag (A3, b3)"]
    names += [f"piston rate {o}" for o in OUTPUTS]
    return [n for n, k in zip(names, keep, strict=True) if k]


def _reduced_filters(
    model: FlapIndicialModel, noncirculatory: Noncirculatory
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Diagonal reduced-time realisation ``x' = -lam x + B u``, ``y = C x + D u``.

    ``u = (delta, q)``. Returns ``lam`` (n,), ``B`` (n, 2), ``C`` (3, n), ``D`` (3, 2) and the
    mask of the filters kept (those with a nonzero output; see :func:`_filter_names`).  The
    apparent-mass mode's feedthrough of ``delta_ddot`` is added by the caller.
    """
    cst = model.constants
    b2 = model.beta**2
    g = model.circulatory_gain
    jump = model.wake_jump
    lam: list[float] = [cst.b1 * b2, cst.b2 * b2]
    B: list[np.ndarray] = [model.alpha_qs, model.alpha_qs]
    cols: list[np.ndarray] = [g * cst.A1 * cst.b1 * b2, g * cst.A2 * cst.b2 * b2]
    D = np.zeros((3, 2))
    indicial = noncirculatory == "indicial"
    if noncirculatory not in ("indicial", "apparent_mass"):
        raise InputError(
            f"noncirculatory must be 'indicial' or 'apparent_mass', got {noncirculatory!r}"
        )
    # initial value of the wake function: built up over the acoustic time (indicial form) or
    # instantaneous (Theodorsen's limit)
    lam.append(1.0 / model.t_camber)
    B.append(model.alpha_qs)
    if indicial:
        cols.append(g * jump / model.t_camber)
    else:
        cols.append(np.zeros(3))
        D += np.outer(g * jump, model.alpha_qs)
    for j in range(3):
        lam.append(1.0 / model.t_delta[j])
        B.append(np.array([1.0, 0.0]))
        col = np.zeros(3)
        if indicial:
            col[j] = -model.piston[j] / model.t_delta[j]
            D[j, 0] += model.piston[j]
        cols.append(col)
    # camber (non-wake steady) loads: (1 - A3) over the acoustic time, A3 with the b3 lag
    lam.append(1.0 / model.t_camber)
    B.append(np.array([1.0, 0.0]))
    if indicial:
        cols.append((1.0 - cst.A3) * model.camber / model.t_camber)
    else:
        cols.append(np.zeros(3))
        D[:, 0] += (1.0 - cst.A3) * model.camber
    lam.append(cst.b3 * b2)
    B.append(np.array([1.0, 0.0]))
    cols.append(cst.A3 * model.camber * cst.b3 * b2)
    for j in range(3):
        lam.append(1.0 / model.t_rate[j])
        B.append(np.array([0.0, 1.0]))
        col = np.zeros(3)
        if indicial:
            col[j] = -model.piston_rate[j] / model.t_rate[j]
            D[j, 1] += model.piston_rate[j]
        cols.append(col)
    C = np.array(cols).T
    keep = np.any(C != 0.0, axis=0)
    return (np.array(lam)[keep], np.array(B)[keep], C[:, keep], D, keep)


@dataclass(frozen=True)
class StateSpace:
    """Continuous linear model ``x_dot = A x + B u``, ``y = C x + D u`` in physical time.

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
        System matrices; time in [s].
    inputs : tuple of str
        Input names with units.
    outputs : tuple of str
        Output names with units.
    states : tuple of str
        State names.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    states: tuple[str, ...] = field(default=())

    def scaled_outputs(self, factors: ArrayLike) -> StateSpace:
        """Return the same model with each output multiplied by ``factors[j]``."""
        f = np.asarray(factors, dtype=float).reshape(-1, 1)
        return StateSpace(self.A, self.B, self.C * f, self.D * f, self.inputs, self.outputs,
                          self.states)  # fmt: skip


def load_scaling(density: float, velocity: float, chord: float) -> np.ndarray:
    """Factors turning (c_l, c_m, c_h) into loads per unit span (N/m, N m/m, N m/m).

    Parameters
    ----------
    density : float
        Air density [kg/m^3].
    velocity : float
        Section velocity [m/s].
    chord : float
        Chord [m].

    Returns
    -------
    numpy.ndarray
        ``(q c, q c^2, q c^2)`` with ``q = 0.5 rho V^2``.
    """
    rho = _check_positive("density", density)
    V = _check_positive("velocity", velocity)
    c = _check_positive("chord", chord)
    qd = 0.5 * rho * V * V
    return np.array([qd * c, qd * c * c, qd * c * c])


def flap_state_space(
    mach: float,
    velocity: float,
    chord: float,
    flap_chord_ratio: float,
    constants: ConstantsArg = MACH_BLENDED,
    density: float | None = None,
    noncirculatory: Noncirculatory = "indicial",
) -> StateSpace:
    """State-space form of the indicial flap model in physical time.

    Parameters
    ----------
    mach : float
        Mach number [-], in (0, 1).
    velocity : float
        Section velocity ``V`` [m/s].
    chord : float
        Chord ``c`` [m].
    flap_chord_ratio : float
        Flap chord / chord [-], in (0, 1).
    constants : IndicialConstants or str, optional
        Circulatory indicial constants (default ``"mach-blended"``, see
        :func:`mach_blended_constants`).
    density : float, optional
        Air density [kg/m^3]. If given, outputs are loads per unit span: lift [N/m],
        quarter-chord pitching moment [N m/m], hinge moment [N m/m]; otherwise the coefficients
        ``c_l``, ``c_m``, ``c_h``.
    noncirculatory : {"indicial", "apparent_mass"}, optional
        Piston-theory indicial noncirculatory terms (default) or Theodorsen's exact
        incompressible terms as direct feedthrough.

    Returns
    -------
    StateSpace
        Inputs ``delta`` [rad], ``delta_dot`` [rad/s], ``delta_ddot`` [rad/s^2]; the
        ``delta_ddot`` column is zero in the indicial form.
    """
    V = _check_positive("velocity", velocity)
    c = _check_positive("chord", chord)
    model = flap_indicial_model(mach, flap_chord_ratio, constants)
    lam, Br, Cr, Dr, keep = _reduced_filters(model, noncirculatory)
    b = c / 2.0
    w = V / b  # d/dt = (V/b) d/ds
    # (delta, q) = M_in (delta, delta_dot, delta_ddot)
    M_in = np.array([[1.0, 0.0, 0.0], [0.0, c / V, 0.0]])
    A = np.diag(-w * lam)
    B = w * Br @ M_in
    C = Cr.copy()
    D = Dr @ M_in
    if noncirculatory == "apparent_mass":
        # Theodorsen: N1 d(delta)/ds + N2 d2(delta)/ds2, d/ds = (b/V) d/dt (camber in Dr)
        D = D + np.column_stack([np.zeros(3), model.n1 * b / V, model.n2 * (b / V) ** 2])
    if density is None:
        outputs = ("c_l [-]", "c_m quarter chord [-]", "c_h [-]")
    else:
        outputs = ("lift [N/m]", "moment quarter chord [N m/m]", "hinge moment [N m/m]")
    ss = StateSpace(A=A, B=B, C=C, D=D, inputs=("delta [rad]", "delta_dot [rad/s]",
                    "delta_ddot [rad/s^2]"), outputs=outputs,
                    states=tuple(_filter_names(keep)))  # fmt: skip
    if density is not None:
        ss = ss.scaled_outputs(load_scaling(density, V, c))
    return ss


def frequency_response(ss: StateSpace, omega: ArrayLike) -> np.ndarray:
    """Transfer matrix ``G(i omega) = C (i omega I - A)^-1 B + D``.

    Parameters
    ----------
    ss : StateSpace
        The model.
    omega : array_like
        Circular frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        Complex array of shape ``omega.shape + (n_outputs, n_inputs)``.
    """
    om = np.asarray(omega, dtype=float)
    if np.any(~np.isfinite(om)):
        raise InputError("omega must be finite")
    n = ss.A.shape[0]
    flat = om.reshape(-1)
    out = np.empty((flat.size,) + ss.D.shape, dtype=complex)
    eye = np.eye(n)
    for i, w in enumerate(flat):
        out[i] = ss.C @ np.linalg.solve(1j * w * eye - ss.A, ss.B) + ss.D if n else ss.D
    return out.reshape(om.shape + ss.D.shape)


def flap_frequency_response(ss: StateSpace, omega: ArrayLike) -> np.ndarray:
    """Response per radian of ``delta = Re(delta0 e^{i omega t})`` (inputs combined).

    Parameters
    ----------
    ss : StateSpace
        Model from :func:`flap_state_space` (inputs delta, delta_dot, delta_ddot).
    omega : array_like
        Circular frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        Complex array ``omega.shape + (n_outputs,)``.
    """
    om = np.asarray(omega, dtype=float)
    G = frequency_response(ss, om)
    u = np.stack([np.ones_like(om), 1j * om, -(om**2)], axis=-1)
    return np.einsum("...ij,...j->...i", G, u)


def harmonic_coefficients(
    mach: float,
    reduced_frequency: float,
    flap_chord_ratio: float,
    constants: ConstantsArg = MACH_BLENDED,
    noncirculatory: Noncirculatory = "indicial",
) -> dict[str, complex]:
    """Complex c_l, c_m (quarter chord), c_h per radian of harmonic flap motion.

    Evaluates the state-space transfer function at ``i omega`` (exact for the model).

    Parameters
    ----------
    mach : float
        Mach number [-].
    reduced_frequency : float
        ``k = omega c / (2 V)`` [-], >= 0.
    flap_chord_ratio : float
        Flap chord / chord [-].
    constants : IndicialConstants or str, optional
        Circulatory indicial constants (default ``"mach-blended"``, see
        :func:`mach_blended_constants`).
    noncirculatory : {"indicial", "apparent_mass"}, optional
        Treatment of the noncirculatory loads.

    Returns
    -------
    dict
        ``{"lift": complex, "moment": complex, "hinge": complex}``.
    """
    k = float(reduced_frequency)
    if not np.isfinite(k) or k < 0:
        raise InputError(f"reduced frequency must be finite and >= 0, got {reduced_frequency!r}")
    # with V = 1 m/s and c = 2 m (b = 1 m), physical time equals reduced time and omega = k
    ss = flap_state_space(mach, 1.0, 2.0, flap_chord_ratio, constants,
                          noncirculatory=noncirculatory)  # fmt: skip
    r = flap_frequency_response(ss, k)
    return {name: complex(r[j]) for j, name in enumerate(OUTPUTS)}


@dataclass(frozen=True)
class IndicialResponse:
    """Time series of the indicial model.

    Attributes
    ----------
    time : numpy.ndarray
        Time [s].
    lift, moment, hinge : numpy.ndarray
        c_l, c_m (quarter chord), c_h [-].
    """

    time: np.ndarray
    lift: np.ndarray
    moment: np.ndarray
    hinge: np.ndarray


def _foh_weights(lam: float, h: float) -> tuple[float, float, float]:
    """Exact weights of ``x' = -lam x + u`` over a step ``h`` with ``u`` linear in the step."""
    x = lam * h
    E = np.exp(-x)
    if x < 1e-3:
        i0 = h * (1.0 - x / 2.0 + x * x / 6.0 - x**3 / 24.0)
        i1 = h * (0.5 - x / 6.0 + x * x / 24.0 - x**3 / 120.0)
    else:
        i0 = -np.expm1(-x) / lam
        i1 = (x + np.expm1(-x)) / (lam * x)
    return E, i0 - i1, i1


def indicial_response(
    delta: ArrayLike,
    dt: float,
    mach: float,
    velocity: float,
    chord: float,
    flap_chord_ratio: float,
    constants: ConstantsArg = MACH_BLENDED,
    delta_rate: ArrayLike | None = None,
    scheme: Literal["exact", "paper"] = "exact",
) -> IndicialResponse:
    """Recursive time-domain solution of the indicial flap model (paper eqs. 3-7, 10-14).

    The history starts from rest: ``delta[0]`` is applied as a step at ``t = 0``.

    Parameters
    ----------
    delta : array_like
        Flap deflection samples [rad], uniformly spaced.
    dt : float
        Sample interval [s].
    mach : float
        Mach number [-].
    velocity : float
        Section velocity [m/s].
    chord : float
        Chord [m].
    flap_chord_ratio : float
        Flap chord / chord [-].
    constants : IndicialConstants or str, optional
        Circulatory indicial constants (default ``"mach-blended"``, see
        :func:`mach_blended_constants`).
    delta_rate : array_like, optional
        Flap rate samples [rad/s]; default second-order finite differences of ``delta``
        (``numpy.gradient``).
    scheme : {"exact", "paper"}, optional
        ``"exact"``: exponential recursions exact for inputs linear within each step (second
        order). ``"paper"``: the paper's one-step forms, eqs. (4), (6)-(7), (11), (13)-(14)
        (first order).

    Returns
    -------
    IndicialResponse
    """
    # imported here: scipy.signal costs 1.4 s to import on the 2-core machine, and a prediction
    # (the state-space form) never needs it
    from scipy.signal import lfilter

    d = np.asarray(delta, dtype=float)
    if d.ndim != 1 or d.size < 2 or np.any(~np.isfinite(d)):
        raise InputError("delta must be a 1-D finite array with at least 2 samples")
    dt = _check_positive("dt", dt)
    V = _check_positive("velocity", velocity)
    c = _check_positive("chord", chord)
    if delta_rate is None:
        rate = np.gradient(d, dt)
    else:
        rate = np.asarray(delta_rate, dtype=float)
        if rate.shape != d.shape or np.any(~np.isfinite(rate)):
            raise InputError("delta_rate must be finite and have the shape of delta")
    model = flap_indicial_model(mach, flap_chord_ratio, constants)
    lam, Br, Cr, Dr, _ = _reduced_filters(model, "indicial")
    u = np.stack([d, rate * c / V])  # (delta, q)
    h = 2.0 * V * dt / c  # reduced time step
    y = Dr @ u
    if scheme == "exact":
        for i in range(lam.size):
            ui = Br[i] @ u
            E, w0, w1 = _foh_weights(lam[i], h)
            v = np.empty_like(ui)
            v[0] = 0.0
            v[1:] = w0 * ui[:-1] + w1 * ui[1:]
            x = lfilter([1.0], [1.0, -E], v)
            y += np.outer(Cr[:, i], x)
    elif scheme == "paper":
        # deficiency form: each filter's contribution to y is g_i (u_i - X_i / (...)), written
        # with increments of the input as in eqs. (4) and (7)
        for i in range(lam.size):
            ui = Br[i] @ u
            E = np.exp(-lam[i] * h)
            du = np.diff(ui, prepend=0.0)
            # X_n = X_{n-1} E + du_n  (eq. 4 / eq. 7 with K1 increments); state x = (u - X)/lam
            X = lfilter([1.0], [1.0, -E], du)
            x = (ui - X) / lam[i]
            y += np.outer(Cr[:, i], x)
    else:
        raise InputError(f"scheme must be 'exact' or 'paper', got {scheme!r}")
    t = dt * np.arange(d.size)
    return IndicialResponse(time=t, lift=y[0], moment=y[1], hinge=y[2])


def simulate(ss: StateSpace, t: ArrayLike, u: ArrayLike) -> np.ndarray:
    """Time response of a :class:`StateSpace` from rest (inputs linear between samples).

    Parameters
    ----------
    ss : StateSpace
        The model.
    t : array_like
        Uniform times [s], shape (n,).
    u : array_like
        Inputs, shape (n, n_inputs).

    Returns
    -------
    numpy.ndarray
        Outputs, shape (n, n_outputs).
    """
    from scipy.signal import lsim

    _, y, _ = lsim((ss.A, ss.B, ss.C, ss.D), np.asarray(u, dtype=float), np.asarray(t, float))
    return np.atleast_2d(y.T).T if y.ndim == 1 else y
