"""A test point of the coupled model: the operating condition and the parameter overrides.

Two typed values describe what :func:`smartrotor.physics.model.predict` computes:

- :class:`Condition` -- where the rotor runs and how the bender is driven (rotor speed, drive
  frequency, voltage, ac bias, collective, environment, thrust bearing) and which couplings of
  the paper's studies are switched on; SI units.
- :class:`Overrides` -- configuration values replaced for this prediction (hinge friction
  coefficient, actuator damping ratio, linkage arm, a mass-balanced flap); SI units.

:func:`operating_point` builds both from the units of a run sheet and the command line (rpm, Hz,
deg, mbar, mil); it is what the keyword form of ``predict`` calls.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from smartrotor.config import Rotor
from smartrotor.errors import InputError
from smartrotor.physics import COUPLINGS, ENVIRONMENTS, FLAP_LOADS
from smartrotor.physics.environment import SEA_LEVEL_SPEED_OF_SOUND
from smartrotor.units import METRE_PER_MIL, rpm_to_rad_s

#: the blade's aerodynamics are subsonic (Prandtl-Glauert, the compressible indicial set): the
#: hover tip Mach number must stay below this
MAX_TIP_MACH = 0.95
#: the drive frequencies taken [Hz]: benders are driven at 1-200 Hz (the paper: 5-100 Hz), the
#: model's actuator modes lie below 1 kHz.  A run sheet's 1e308 Hz reached the solvers as an
#: overflow; below 1 Hz one period holds so many cycles of the actuator's modes that the friction
#: solution refines for minutes (0.1 Hz: over 100 s, and it stalled a campaign's predictions)
MIN_EXCITATION_HZ = 1.0
MAX_EXCITATION_HZ = 1.0e4
#: the largest ac-bias ratio N taken (the circuit of paper Fig. 22, used at 3:1): the drive
#: along the poling direction grows with N, and N = 30 gave a flap amplitude of 83 deg as ok
MAX_AC_BIAS = 10.0
#: the lowest rotor speed of a turning rotor [rpm] (0 is a rotor at rest): the blade's
#: aerodynamics divide by the section speed squared, and 1e-300 rpm reached them as a division by
#: zero (1e-160 rpm: a singular matrix; below 1e-12 rpm the stability verdict was round-off)
MIN_RPM = 1.0


def _number(name: str, value: object, optional: bool = False) -> float | None:
    """``value`` as a float, refusing what is not a real number (a string, a bool, None).

    The keyword API takes numbers only: ``"95"`` would be a typo of the caller, ``True`` for
    ``rpm`` a swapped argument.
    """
    kind = type(value)
    if kind is float or kind is int:          # the usual case, before the slower ABC test
        return float(value)
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} must be a number (got {value!r} of type "
                         f"{type(value).__name__})")
    return float(value)


def _flag(name: str, value: object, optional: bool = False) -> bool | None:
    """``value`` as a bool, refusing anything else (``"no"`` is a true string in Python)."""
    if value is None and optional:
        return None
    if value is True or value is False:
        return value
    if not isinstance(value, np.bool_):
        raise InputError(f"{name} must be True or False (got {value!r} of type "
                         f"{type(value).__name__})")
    return bool(value)

__all__ = ["COUPLINGS", "ENVIRONMENTS", "FLAP_LOADS", "Condition", "Overrides", "operating_point"]


@dataclass(frozen=True)
class Condition:
    """One operating condition, in SI units.

    Attributes
    ----------
    omega : float
        Rotor speed [rad/s] (>= 0).
    excitation_hz : float
        Bender drive frequency [Hz] (> 0).
    voltage_rms : float
        Rms of the drive sine [V] (>= 0).
    ac_bias : float
        Ac-bias amplification N (1 = pure sine).
    collective : float
        Collective pitch [rad].
    environment : {"hover", "vacuum"}
    pressure : float or None
        Vacuum-chamber pressure [Pa] (default 3 mbar).
    bearing : bool or None
        Thrust bearing fitted (default from the configuration).
    coupling : {"full", "none", "aero", "inertial"}
        Blade-motion coupling terms on the actuator (paper Figs. 7, 8).
    flap_loads : {"full", "lift", "moment"}
        Flap loads on the blade (paper Fig. 11: hypothetical pure-lift / pure-moment flap).
    """

    omega: float
    excitation_hz: float
    voltage_rms: float
    ac_bias: float = 1.0
    collective: float = 0.0
    environment: str = "hover"
    pressure: float | None = None
    bearing: bool | None = None
    coupling: str = "full"
    flap_loads: str = "full"

    def __post_init__(self) -> None:
        for name in ("omega", "excitation_hz", "voltage_rms", "ac_bias", "collective"):
            if type(getattr(self, name)) is not float:       # (replace() passes floats again)
                object.__setattr__(self, name, _number(name, getattr(self, name)))
        if self.pressure is not None and type(self.pressure) is not float:
            object.__setattr__(self, "pressure", _number("pressure", self.pressure))
        if self.bearing is not None and self.bearing is not True and self.bearing is not False:
            object.__setattr__(self, "bearing", _flag("bearing", self.bearing))
        checks = [
            (math.isfinite(self.omega) and self.omega >= 0,
             f"rotor speed must be >= 0 (got {self.omega!r} rad/s)"),
            (math.isfinite(self.excitation_hz)
             and MIN_EXCITATION_HZ <= self.excitation_hz <= MAX_EXCITATION_HZ,
             f"the excitation frequency must be in [{MIN_EXCITATION_HZ:g}, "
             f"{MAX_EXCITATION_HZ:g}] Hz (got {self.excitation_hz!r})"),
            (math.isfinite(self.voltage_rms) and self.voltage_rms >= 0,
             f"voltage_rms must be >= 0 V (got {self.voltage_rms!r})"),
            (math.isfinite(self.ac_bias) and 1 <= self.ac_bias <= MAX_AC_BIAS,
             f"ac_bias must be in [1, {MAX_AC_BIAS:g}] (1 = pure sine; got {self.ac_bias!r})"),
            (math.isfinite(self.collective) and abs(self.collective) <= math.radians(30),
             f"collective must be within +-30 deg (got {math.degrees(self.collective):.4g} deg)"),
            (self.omega == 0 or self.omega >= rpm_to_rad_s(MIN_RPM),
             f"rotor speed must be 0 or at least {MIN_RPM:g} rpm (got {self.omega!r} rad/s)"),
            (self.environment in ENVIRONMENTS,
             f"environment must be one of {', '.join(ENVIRONMENTS)} (got {self.environment!r})"),
            (self.pressure is None or self.environment == "vacuum",
             "a pressure is taken only in the vacuum chamber (environment 'vacuum'); hover is "
             f"sea-level standard air (got {self.pressure!r} Pa in {self.environment!r})"),
            (self.coupling in COUPLINGS,
             f"coupling must be one of {', '.join(COUPLINGS)} (got {self.coupling!r})"),
            (self.flap_loads in FLAP_LOADS,
             f"flap_loads must be one of {', '.join(FLAP_LOADS)} (got {self.flap_loads!r})"),
        ]
        for ok, message in checks:
            if not ok:
                raise InputError(message)

    def structure_key(self) -> tuple:
        """Return what the assembled matrices depend on (everything but the drive).

        Points that share it share every matrix of the coupled model; only the forcing differs
        (:meth:`smartrotor.physics.coupled.CoupledModel.with_drive`).
        """
        return (self.omega, self.collective, self.environment, self.pressure, self.bearing,
                self.coupling, self.flap_loads)


@dataclass(frozen=True)
class Overrides:
    """Configuration values replaced for one prediction (SI units; None keeps the file's).

    Attributes
    ----------
    mu : float or None
        Hinge friction coefficient [-] (with and without the bearing).
    zeta : float or None
        Actuator modal damping ratio [-].
    linkage_arm : float or None
        Linkage arm d [m].
    mass_balanced : bool
        Flap c.g. on the hinge, keeping the flap's own inertia about its c.g. (paper Fig. 8).
    """

    mu: float | None = None
    zeta: float | None = None
    linkage_arm: float | None = None
    mass_balanced: bool = False

    def __post_init__(self) -> None:
        for name in ("mu", "zeta", "linkage_arm"):
            value = getattr(self, name)
            if value is not None and type(value) is not float:
                object.__setattr__(self, name, _number(name, value))
        if self.mass_balanced is not True and self.mass_balanced is not False:
            object.__setattr__(self, "mass_balanced", _flag("mass_balanced", self.mass_balanced))
        if self.zeta is not None and not (math.isfinite(self.zeta) and 0 <= self.zeta < 1):
            raise InputError(f"zeta must lie in [0, 1) (got {self.zeta!r})")
        if self.linkage_arm is not None and not (math.isfinite(self.linkage_arm)
                                                 and self.linkage_arm > 0):
            raise InputError(f"linkage arm must be > 0 (got {self.linkage_arm!r} m)")
        if self.mu is not None and not (math.isfinite(self.mu) and self.mu >= 0):
            raise InputError(f"mu must be >= 0 (got {self.mu!r})")

    def apply(self, rotor: Rotor) -> Rotor:
        """Return ``rotor`` with these values (the same object when there are none)."""
        changes: dict[str, float] = {}
        if self.zeta is not None:
            changes["damping.actuator_modal_damping"] = self.zeta
        if self.linkage_arm is not None:
            changes["bender.linkage_arm"] = self.linkage_arm
        if self.mu is not None:
            changes["friction.mu_bearing"] = self.mu
            changes["friction.mu_no_bearing"] = self.mu
        if self.mass_balanced:
            f = rotor.flap
            changes["flap.inertia_about_hinge"] = (f.inertia_about_hinge
                                                   - f.mass * f.cg_aft_of_hinge**2)
            changes["flap.cg_aft_of_hinge"] = 0.0
        return rotor.with_values(**changes) if changes else rotor


def operating_point(rotor: Rotor, rpm: float, excitation_hz: float | None = None,
                    harmonic: float | None = None, voltage_rms: float | None = None,
                    ac_bias: float = 1.0, collective_deg: float = 0.0, environment: str = "hover",
                    pressure_mbar: float | None = None, bearing: bool | None = None,
                    coupling: str = "full", flap_loads: str = "full", mu: float | None = None,
                    zeta: float | None = None, linkage_mil: float | None = None,
                    mass_balanced: bool = False) -> tuple[Condition, Overrides]:
    """Condition and overrides of a test point given in the units of a run sheet.

    Parameters
    ----------
    rotor : Rotor
        Configuration (gives the default drive voltage).
    rpm : float
        Rotor speed [rpm] (>= 0).
    excitation_hz : float, optional
        Drive frequency [Hz]; or give ``harmonic``.
    harmonic : float, optional
        Drive frequency as a multiple of the rotor speed [per rev].
    voltage_rms : float, optional
        Rms of the drive sine [V] (default: the configuration's rated voltage).
    ac_bias : float
        Ac-bias amplification N (default 1 = pure sine; the Mach tests used 3).
    collective_deg : float
        Collective pitch [deg].
    environment : {"hover", "vacuum"}
        Sea-level air or the vacuum chamber.
    pressure_mbar : float, optional
        Vacuum-chamber pressure [mbar] (default 3).
    bearing : bool, optional
        Thrust bearing fitted (default: the configuration's).
    coupling : {"full", "none", "aero", "inertial"}
        Blade-motion coupling on the actuator (paper Figs. 7, 8).
    flap_loads : {"full", "lift", "moment"}
        Flap loads on the blade (paper Fig. 11).
    mu : float, optional
        Hinge friction coefficient [-].
    zeta : float, optional
        Actuator modal damping ratio [-].
    linkage_mil : float, optional
        Linkage arm [mil].
    mass_balanced : bool
        Flap c.g. on the hinge (paper Fig. 8).

    Returns
    -------
    Condition, Overrides

    Raises
    ------
    InputError
        Naming the value that is out of range or missing.
    """
    rpm = _number("rpm", rpm)
    excitation_hz = _number("excitation_hz", excitation_hz, optional=True)
    harmonic = _number("harmonic", harmonic, optional=True)
    voltage_rms = _number("voltage_rms", voltage_rms, optional=True)
    ac_bias = _number("ac_bias", ac_bias)
    collective_deg = _number("collective_deg", collective_deg)
    pressure_mbar = _number("pressure_mbar", pressure_mbar, optional=True)
    linkage_mil = _number("linkage_mil", linkage_mil, optional=True)
    if not (math.isfinite(rpm) and rpm >= 0):
        raise InputError(f"rpm must be >= 0 (got {rpm!r})")
    if 0 < rpm < MIN_RPM:
        raise InputError(f"rpm must be 0 (a rotor at rest) or at least {MIN_RPM:g} (got "
                         f"{rpm!r})")
    tip_mach = rpm_to_rad_s(rpm) * rotor.rotor.radius / SEA_LEVEL_SPEED_OF_SOUND
    if tip_mach >= MAX_TIP_MACH:
        raise InputError(f"rpm {rpm:g} gives a hover tip Mach number of {tip_mach:.3g} on the "
                         f"{rotor.rotor.radius:.3g} m rotor: the model's aerodynamics are "
                         f"subsonic (tip Mach < {MAX_TIP_MACH:g})")
    if (excitation_hz is None) == (harmonic is None):
        raise InputError("give exactly one of excitation_hz and harmonic")
    if harmonic is not None:
        if not (math.isfinite(harmonic) and harmonic > 0):
            raise InputError(f"harmonic must be > 0 (got {harmonic!r})")
        if rpm <= 0:
            raise InputError("a harmonic of the rotor speed needs rpm > 0; give excitation_hz")
        excitation_hz = harmonic * rpm / 60.0
    v = rotor.drive.rated_voltage_rms if voltage_rms is None else voltage_rms
    pressure = None if pressure_mbar is None else 100.0 * pressure_mbar
    condition = Condition(omega=rpm_to_rad_s(rpm), excitation_hz=float(excitation_hz),
                          voltage_rms=float(v), ac_bias=float(ac_bias),
                          collective=math.radians(collective_deg), environment=environment,
                          pressure=pressure, bearing=bearing, coupling=coupling,
                          flap_loads=flap_loads)
    linkage = None if linkage_mil is None else linkage_mil * METRE_PER_MIL
    return condition, Overrides(mu=mu, zeta=zeta, linkage_arm=linkage,
                                mass_balanced=mass_balanced)
