"""Rotor configurations: YAML files with units and provenance, loaded into SI dataclasses.

A rotor file (``config/rotors/<name>.yaml``) has one mapping per section (``rotor``, ``hub``,
``blade``, ``airfoil``, ``flap``, ``bender``, ``materials``, ``drive``, ``friction``, ``damping``,
``analysis``).  Every parameter is a leaf::

    radius: {value: 3.0, unit: ft, source: paper, note: "6-ft diameter (paper, sec. IV.A)"}

- ``value`` -- a number (or a string/boolean for the few non-numeric settings),
- ``unit`` -- any unit pint understands (``mil`` = 0.001 in); omitted or ``""`` if dimensionless,
- ``source`` -- ``paper`` (cite the section or table in ``note``), ``assumed`` (say why the value
  is reasonable), ``derived`` (say from what) or ``identified`` (say from which data),
- ``note`` -- required for every source: where the value comes from.

The schema of the file is the dataclasses below: each field's metadata gives its SI unit, its
admissible range and a description.  :func:`rotor_json_schema` builds the JSON schema from them, so
the documentation, the schema and the loader cannot drift apart.

Errors are :class:`~smartrotor.errors.ConfigError` with a one-line message naming the file and the
dotted key, e.g. ``froude.yaml: bender.linkage_arm: must be > 0 (got 0 mil)``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from smartrotor.errors import ConfigError, InputError
from smartrotor.fileio import decode_text
from smartrotor.units import to_si
from smartrotor.yamlload import safe_loader

SOURCES = ("paper", "assumed", "derived", "identified")

#: admissible-range checks: name -> (predicate on the SI value, phrase for the error message)
_CHECKS: dict[str, tuple[Any, str]] = {
    "positive": (lambda v: v > 0, "must be > 0"),
    "nonnegative": (lambda v: v >= 0, "must be >= 0"),
    "fraction": (lambda v: 0 < v < 1, "must lie strictly between 0 and 1"),
    "unit_fraction": (lambda v: 0 < v <= 1, "must lie in (0, 1]"),
    "damping": (lambda v: 0 <= v < 1, "must lie in [0, 1) (a damping ratio)"),
    "negative": (lambda v: v < 0, "must be < 0"),
    "angle": (lambda v: abs(v) <= math.pi / 2, "must be within +-90 deg"),
    "any": (lambda v: True, ""),
}


def param(unit: str, check: str = "positive", doc: str = "", kind: str = "quantity",
          choices: tuple[str, ...] = (), default: Any = None, maximum: int | None = None) -> Any:
    """Declare a configuration parameter (a dataclass field with schema metadata).

    Parameters
    ----------
    unit : str
        SI unit the value is stored in (``""`` for dimensionless, ``"rad"`` for angles).
    check : str
        Admissible range, a key of ``_CHECKS``.
    doc : str
        One-line description (shown in reports and in the JSON schema).
    kind : {"quantity", "int", "str", "bool"}
        Type of the value.
    choices : tuple of str
        Admissible values of a ``str`` parameter.
    default : optional
        Value of a model switch added after rotor files were written: a file without the key
        gets it (recorded with ``source: assumed`` and a note saying so); ``None`` means the key
        is required.
    maximum : int, optional
        Largest value of an ``int`` parameter (a count beyond it would take more memory and
        time than a prediction may: a rotor file is untrusted input).
    """
    return field(metadata={"unit": unit, "check": check, "doc": doc, "kind": kind,
                           "choices": choices, "default": default, "maximum": maximum})


# --------------------------------------------------------------------------------------------
# The configuration dataclasses (SI values)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RotorGeometry:
    """Global rotor geometry and operating point."""

    radius: float = param("m", doc="rotor radius R")
    n_blades: int = param("", kind="int", doc="number of blades", maximum=12)
    operating_speed: float = param("rad/s", doc="nominal rotor speed")
    root_cutout: float = param("m", "nonnegative", doc="radius where the lifting blade begins")
    chord: float = param("m", doc="blade chord c")
    twist: float = param("rad", "angle", doc="linear twist, root to tip")


@dataclass(frozen=True)
class Hub:
    """Blade root: the span from the rotation axis to the start of the uniform blade.

    For a bearingless hub (Froude rotor) this is the flexbeam–cuff combination modelled as one
    element with effective properties (paper, sec. IV.A); for a hingeless hub it is the root insert.
    """

    type: str = param("", kind="str", choices=("bearingless", "hingeless"),
                      doc="hub type")
    root_offset: float = param("m", "nonnegative",
                               doc="radius of the clamped root (start of the root element)")
    root_element_length: float = param("m", doc="length of the root (flexbeam-cuff) element")
    root_flap_stiffness: float = param("N*m**2", doc="averaged flap bending stiffness of the root")
    root_mass_per_length: float = param("kg/m", doc="averaged mass per length of the root")
    root_torsion_stiffness: float = param("N*m**2", doc="effective torsion stiffness of the root "
                                          "(cuff / torque tube)")
    root_polar_inertia: float = param("kg*m", doc="pitch inertia per length of the root element")


@dataclass(frozen=True)
class BladeSection:
    """Uniform section properties of the blade outboard of the root element."""

    mass_per_length: float = param("kg/m", doc="mass per unit length m")
    flap_stiffness: float = param("N*m**2", doc="flapwise bending stiffness EI")
    torsion_stiffness: float = param("N*m**2", doc="torsion stiffness GJ")
    polar_inertia: float = param("kg*m", doc="polar mass moment of inertia per length m k_m^2")
    mass_radius_flapwise: float = param("m", "nonnegative",
                                        doc="flapwise mass radius of gyration k_m1")
    mass_radius_chordwise: float = param("m", doc="chordwise mass radius of gyration k_m2")
    elastic_axis_from_leading_edge: float = param("m", "nonnegative",
                                                  doc="elastic (feathering) axis aft of the LE")
    cg_aft_of_elastic_axis: float = param("m", "any", doc="section c.g. aft of the elastic axis")
    ac_aft_of_elastic_axis: float = param("m", "any",
                                          doc="aerodynamic centre aft of the elastic axis")
    actuator_added_mass_fraction: float = param(
        "", "nonnegative", doc="mass of actuator system and balance weights / blade mass")


@dataclass(frozen=True)
class Airfoil:
    """Two-dimensional section aerodynamics (quasi-steady, attached flow)."""

    name: str = param("", kind="str", doc="airfoil designation")
    lift_slope: float = param("1/rad", doc="lift-curve slope a")
    profile_drag: float = param("", "nonnegative", doc="profile drag coefficient c_d0")


@dataclass(frozen=True)
class Flap:
    """Trailing-edge flap geometry, mass and hinge."""

    span: float = param("m", doc="flap span")
    chord_ratio: float = param("", "fraction", doc="flap chord / blade chord E")
    radial_position_fraction: float = param("", "fraction", doc="flap mid-span radius / R")
    mass: float = param("kg", doc="flap mass M_flap")
    cg_aft_of_hinge: float = param("m", "any", doc="flap c.g. aft of the hinge axis x_cg")
    inertia_about_hinge: float = param("kg*m**2", doc="flap mass moment of inertia I_delta")
    hinge_tube_inner_radius: float = param("m", doc="inner radius r1 of the hinge-tube contact")
    hinge_tube_outer_radius: float = param("m", doc="outer radius r2 of the hinge-tube contact")
    bearing_inner_radius: float = param("m", doc="inner radius of the thrust-bearing contact")
    bearing_outer_radius: float = param("m", doc="outer radius of the thrust-bearing contact")
    load_effectiveness: float = param(
        "", "unit_fraction", doc="flap-load effectiveness: measured / thin-airfoil flap lift, "
        "moment and hinge moment of a two-dimensional section (gap, boundary layer)")


@dataclass(frozen=True)
class Material:
    """An isotropic (or transversely isotropic piezo) layer material."""

    youngs_modulus: float = param("Pa", doc="Young's modulus")
    density: float = param("kg/m**3", doc="density")
    d31: float = param("m/V", "any", doc="piezoelectric strain coefficient (0 if passive)")
    depoling_field: float = param("V/m", "nonnegative",
                                  doc="largest field against the polarization (0 if passive)")


@dataclass(frozen=True)
class Layer:
    """One piezoceramic layer of the bender, counted outward from the shim."""

    material: str = param("", kind="str", doc="name of an entry in `materials`")
    thickness: float = param("m", doc="layer thickness")
    side: str = param("", kind="str", choices=("top", "bottom"), doc="side of the shim")
    signal: str = param("", kind="str", choices=("s1", "s2"),
                        doc="drive signal of the ac-bias circuit (S1: top layers, S2: bottom)")
    length_fraction: float = param("", "unit_fraction",
                                   doc="layer length / bender free length (stepped taper)")


@dataclass(frozen=True)
class Bender:
    """Piezo bender (cantilevered chordwise) and linkage to the flap."""

    free_length: float = param("m", doc="cantilevered length L")
    width_root: float = param("m", doc="width at the clamp")
    width_tip: float = param("m", doc="width at the tip (linear taper)")
    root_aft_of_elastic_axis: float = param(
        "m", "any", doc="chordwise position of the clamp aft of the blade elastic axis")
    shim_material: str = param("", kind="str", doc="name of an entry in `materials`")
    shim_thickness: float = param("m", doc="shim thickness")
    linkage_arm: float = param("m", doc="linkage arm d (flap hinge to bender contact)")
    layers: tuple[Layer, ...] = field(default=(), metadata={"kind": "layers", "doc":
                                                            "piezoceramic layers"})


@dataclass(frozen=True)
class Drive:
    """Bender drive electronics."""

    rated_voltage_rms: float = param("V", doc="rated sine drive amplitude (rms)")
    ac_bias: float = param("", doc="default ac-bias amplification N (1 = pure sine)")


@dataclass(frozen=True)
class Friction:
    """Coulomb friction at the flap hinge (paper eq. 27)."""

    mu_no_bearing: float = param("", "nonnegative", doc="friction coefficient, hinge tubes")
    mu_bearing: float = param("", "nonnegative", doc="friction coefficient, thrust bearing")
    bearing_installed: bool = param("", kind="bool", doc="thrust bearing fitted by default")


@dataclass(frozen=True)
class Damping:
    """Damping of the actuator and of the blade."""

    actuator_modal_damping: float = param("", "damping", doc="modal damping ratio of the "
                                          "bender-flap modes zeta")
    blade_structural_damping: float = param("", "damping",
                                            doc="modal damping ratio of the blade modes")


#: Indicial constants of the flap section (names of smartrotor.physics.aero.indicial).
FLAP_INDICIAL_SETS = ("mach-blended", "compressible", "incompressible", "hariharan-leishman")
#: spanwise models of the flap loads: vortex-lattice finite-span factors, or two-dimensional strips
FLAP_SPAN_MODELS = ("lifting-surface", "strip")
#: lift deficiency of the blade sections' circulatory lift: none (quasi-steady, the paper's),
#: Theodorsen's shed wake, Loewy's returning wake of one active blade in hover
BLADE_LIFT_DEFICIENCY = ("quasi-steady", "theodorsen", "loewy")


@dataclass(frozen=True)
class Analysis:
    """Discretisation and model options of the analysis (paper, sec. III.D.3)."""

    n_blade_elements: int = param("", kind="int", doc="spatial elements along the blade",
                                  maximum=200)
    n_bender_elements: int = param("", kind="int", doc="spatial elements along the bender",
                                   maximum=200)
    n_flap_modes: int = param("", kind="int", doc="blade flap modes kept", maximum=20)
    n_torsion_modes: int = param("", kind="int", doc="blade torsion modes kept", maximum=20)
    n_actuator_modes: int = param("", kind="int", doc="actuator modes kept", maximum=20)
    n_time_elements: int = param("", kind="int", doc="finite elements in time per period "
                                 "(the first mesh; refined up to 512 with friction)", maximum=512)
    time_element_order: int = param("", kind="int", doc="order of the Lagrange time basis",
                                    maximum=12)
    flap_indicial: str = param("", kind="str", choices=FLAP_INDICIAL_SETS,
                               doc="indicial constants of the flap section aerodynamics")
    blade_compressibility: bool = param("", kind="bool", doc="Prandtl-Glauert lift slope of "
                                        "the blade sections (trim and perturbation loads)")
    blade_apparent_mass: bool = param("", kind="bool", doc="noncirculatory (apparent-mass) "
                                      "loads of the blade sections (Theodorsen)")
    flap_span_loads: str = param("", kind="str", choices=FLAP_SPAN_MODELS,
                                 default="strip",
                                 doc="flap loads of a finite-span flap (vortex lattice of the "
                                 "blade) or of a two-dimensional strip")
    blade_lift_deficiency: str = param("", kind="str", choices=BLADE_LIFT_DEFICIENCY,
                                       default="quasi-steady",
                                       doc="lift deficiency of the blade sections' circulatory "
                                       "lift at the drive frequency (quasi-steady: C = 1)")


@dataclass(frozen=True)
class Parameter:
    """Provenance of one configuration value."""

    key: str
    value: Any
    unit: str
    source: str
    note: str
    given: Any = None
    given_unit: str = ""


_SECTIONS: dict[str, type] = {
    "rotor": RotorGeometry,
    "hub": Hub,
    "blade": BladeSection,
    "airfoil": Airfoil,
    "flap": Flap,
    "bender": Bender,
    "drive": Drive,
    "friction": Friction,
    "damping": Damping,
    "analysis": Analysis,
}


@dataclass(frozen=True)
class Rotor:
    """A complete rotor configuration in SI units, with the provenance of every value."""

    name: str
    description: str
    rotor: RotorGeometry
    hub: Hub
    blade: BladeSection
    airfoil: Airfoil
    flap: Flap
    bender: Bender
    materials: Mapping[str, Material]
    drive: Drive
    friction: Friction
    damping: Damping
    analysis: Analysis
    provenance: Mapping[str, Parameter]
    source_file: str = ""

    @property
    def flap_radius(self) -> float:
        """Radius of the flap mid-span [m]."""
        return self.flap.radial_position_fraction * self.rotor.radius

    @property
    def flap_chord(self) -> float:
        """Flap chord [m]."""
        return self.flap.chord_ratio * self.rotor.chord

    def material(self, name: str) -> Material:
        """Return a material by name."""
        return self.materials[name]

    def with_values(self, **changes: Any) -> Rotor:
        """Return a copy with some values replaced, keyed by dotted name.

        Parameters
        ----------
        **changes
            ``"section__field"`` (double underscore) or pass a dict via
            ``with_values(**{"bender.linkage_arm": 2e-3})``; values are SI.

        Notes
        -----
        The provenance of each changed value becomes ``source="override"``.
        """
        rotor = self
        prov = dict(self.provenance)
        for dotted, value in changes.items():
            section, _, name = dotted.replace("__", ".").partition(".")
            part = getattr(rotor, section, None)
            if part is None or not dataclasses.is_dataclass(part) or not hasattr(part, name):
                raise InputError(f"unknown configuration key {dotted!r}")
            rotor = dataclasses.replace(rotor, **{section: dataclasses.replace(part,
                                                                               **{name: value})})
            old = prov.get(f"{section}.{name}")
            unit = old.unit if old else ""
            prov[f"{section}.{name}"] = Parameter(f"{section}.{name}", value, unit, "override",
                                                  "set by the caller")
        return dataclasses.replace(rotor, provenance=MappingProxyType(prov))


# --------------------------------------------------------------------------------------------
# Loading and validation
# --------------------------------------------------------------------------------------------

def _fail(file: str, key: str, message: str) -> ConfigError:
    return ConfigError(f"{file}: {key}: {message}")


def _leaf(raw: Any, file: str, key: str) -> Mapping[str, Any]:
    if not isinstance(raw, Mapping):
        return _raise(file, key, "must be a mapping {value, unit, source, note}, got "
                      f"{type(raw).__name__} {raw!r}")
    unknown = set(raw) - {"value", "unit", "source", "note"}
    if unknown:
        return _raise(file, key, f"unknown field(s) {sorted(unknown)} "
                      "(a parameter has value, unit, source, note)")
    if "value" not in raw:
        return _raise(file, key, "missing 'value'")
    source = raw.get("source")
    if source is None:
        return _raise(file, key, f"missing 'source' (one of {', '.join(SOURCES)})")
    if source not in SOURCES:
        return _raise(file, key, f"source {source!r} is not one of {', '.join(SOURCES)}")
    note = raw.get("note")
    if not isinstance(note, str) or not note.strip():
        return _raise(file, key, f"missing 'note' (say where the {source} value comes from)")
    return raw


def _raise(file: str, key: str, message: str) -> Any:
    raise _fail(file, key, message)


def _convert(meta: Mapping[str, Any], raw: Mapping[str, Any], file: str, key: str) -> tuple[Any,
                                                                                            str]:
    """Convert one leaf to its SI value; return (value, given unit)."""
    kind = meta["kind"]
    value = raw["value"]
    given_unit = str(raw.get("unit", "") or "")
    if kind == "str":
        if not isinstance(value, str):
            _raise(file, key, f"must be a string, got {value!r}")
        if meta["choices"] and value not in meta["choices"]:
            _raise(file, key, f"{value!r} is not one of {', '.join(meta['choices'])}")
        return value, ""
    if kind == "bool":
        if not isinstance(value, bool):
            _raise(file, key, f"must be true or false, got {value!r}")
        return value, ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        _raise(file, key, f"value must be a number, got {value!r}")
    if not math.isfinite(float(value)):
        _raise(file, key, f"value must be finite, got {value!r}")
    if kind == "int":
        if float(value) != int(value) or int(value) < 1:
            _raise(file, key, f"must be a positive whole number, got {value!r}")
        if given_unit not in ("", "-"):
            _raise(file, key, f"is a count and takes no unit, got {given_unit!r}")
        if meta.get("maximum") is not None and int(value) > meta["maximum"]:
            _raise(file, key, f"must be at most {meta['maximum']}, got {value!r}")
        return int(value), given_unit
    si_unit = meta["unit"]
    if "unit" not in raw and si_unit not in ("",):
        _raise(file, key, f"missing 'unit' (expected a unit convertible to {si_unit!r})")
    try:
        si_value = to_si(float(value), given_unit, si_unit)
    except InputError as exc:
        _raise(file, key, str(exc))
    ok, phrase = _CHECKS[meta["check"]]
    if not ok(si_value):
        shown = f"{value} {given_unit}".strip()
        _raise(file, key, f"{phrase} (got {shown})")
    return si_value, given_unit


def _load_dataclass(cls: type, raw: Any, file: str, prefix: str,
                    prov: dict[str, Parameter]) -> Any:
    if not isinstance(raw, Mapping):
        _raise(file, prefix, f"must be a mapping of parameters, got {type(raw).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(raw) - set(fields))
    if unknown:
        _raise(file, f"{prefix}.{unknown[0]}", f"unknown parameter (known: {', '.join(fields)})")
    values: dict[str, Any] = {}
    for name, f in fields.items():
        key = f"{prefix}.{name}"
        if name not in raw:
            default = f.metadata.get("default")
            if default is None:
                _raise(file, key, "missing")
            values[name] = default
            prov[key] = Parameter(key, default, f.metadata["unit"], "assumed",
                                  "not in the rotor file: the model's default", default)
            continue
        if f.metadata.get("kind") == "layers":
            values[name] = _load_layers(raw[name], file, key, prov)
            continue
        leaf = _leaf(raw[name], file, key)
        value, given_unit = _convert(f.metadata, leaf, file, key)
        values[name] = value
        prov[key] = Parameter(key, value, f.metadata["unit"], leaf["source"],
                              leaf["note"].strip(), leaf["value"], given_unit)
    return cls(**values)


def _load_layers(raw: Any, file: str, key: str, prov: dict[str, Parameter]) -> tuple[Layer, ...]:
    if not isinstance(raw, list) or not raw:
        _raise(file, key, "must be a non-empty list of layers")
    return tuple(_load_dataclass(Layer, item, file, f"{key}[{i}]", prov)
                 for i, item in enumerate(raw))


def _cross_checks(rotor: Rotor, file: str) -> None:
    """Check constraints that involve several parameters."""
    r, hub, flap, bender = rotor.rotor, rotor.hub, rotor.flap, rotor.bender
    if r.root_cutout >= r.radius:
        _raise(file, "rotor.root_cutout", "must be smaller than rotor.radius")
    if hub.root_offset + hub.root_element_length >= r.radius:
        _raise(file, "hub.root_element_length", "root offset + root element must end inside R")
    half = 0.5 * flap.span / r.radius
    if not (flap.radial_position_fraction - half > r.root_cutout / r.radius
            and flap.radial_position_fraction + half <= 1.0):
        _raise(file, "flap.radial_position_fraction", "the flap must lie on the lifting blade")
    for inner, outer in (("hinge_tube_inner_radius", "hinge_tube_outer_radius"),
                         ("bearing_inner_radius", "bearing_outer_radius")):
        if getattr(flap, inner) >= getattr(flap, outer):
            _raise(file, f"flap.{outer}", f"must be larger than flap.{inner}")
    if flap.inertia_about_hinge < flap.mass * flap.cg_aft_of_hinge ** 2 * (1 - 1e-9):
        _raise(file, "flap.inertia_about_hinge",
               "must be at least mass * cg_aft_of_hinge**2 (parallel-axis theorem)")
    for name in [bender.shim_material] + [layer.material for layer in bender.layers]:
        if name not in rotor.materials:
            _raise(file, "bender", f"material {name!r} is not defined under 'materials'")
    for i, layer in enumerate(bender.layers):
        mat = rotor.materials[layer.material]
        if mat.d31 == 0.0:
            _raise(file, f"bender.layers[{i}].material",
                   f"{layer.material!r} is not piezoelectric (d31 = 0)")
        if mat.depoling_field <= 0.0:
            _raise(file, f"materials.{layer.material}.depoling_field",
                   "a piezoelectric material needs a depoling field > 0")
    if bender.width_tip > bender.width_root * 4:
        _raise(file, "bender.width_tip", "is more than four times the root width")
    a = rotor.analysis
    if a.n_flap_modes + a.n_torsion_modes > 3 * a.n_blade_elements:
        _raise(file, "analysis.n_flap_modes", "more modes than the blade mesh can represent")
    if a.n_actuator_modes > 2 * a.n_bender_elements:
        _raise(file, "analysis.n_actuator_modes", "more modes than the bender mesh can represent")


BUNDLED = ("froude", "mach")


def rotor_directory() -> Path:
    """Directory of the bundled rotor files.

    ``$SMARTROTOR_ROTOR_DIR`` if set; else ``config/rotors`` of the source tree when the package
    runs from a checkout; else the copy installed as package data.
    """
    env = os.environ.get("SMARTROTOR_ROTOR_DIR")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    checkout = here.parent / "config" / "rotors"
    if checkout.is_dir():
        return checkout
    return here / "data" / "rotors"


def resolve_rotor_path(name_or_path: str | os.PathLike[str]) -> Path:
    """Map ``froude``/``mach`` (or a path to a YAML file) to a file path."""
    text = os.fspath(name_or_path)
    if text in BUNDLED:
        return rotor_directory() / f"{text}.yaml"
    path = Path(text)
    if not path.suffix and not path.exists():
        raise ConfigError(f"unknown rotor {text!r}: give one of {', '.join(BUNDLED)} or a path "
                          "to a rotor YAML file")
    return path


def load_rotor(name_or_path: str | os.PathLike[str] | Rotor) -> Rotor:
    """Load and validate a rotor configuration.

    Parameters
    ----------
    name_or_path : str or path-like or Rotor
        ``"froude"``, ``"mach"`` (bundled configurations) or the path of a rotor YAML file.
        A :class:`Rotor` is returned unchanged.

    Returns
    -------
    Rotor
        The configuration with every value in SI units and the provenance of each.

    Raises
    ------
    ConfigError
        Naming the file and the key: missing or unknown key, wrong unit, non-physical value.
    """
    if isinstance(name_or_path, Rotor):
        return name_or_path
    path = resolve_rotor_path(name_or_path)
    file = path.name
    try:
        # UTF-8, UTF-16 with its byte-order mark or Windows-1252, as the records and the
        # run sheet (a rotor file saved by a Windows editor)
        text, _ = decode_text(path.read_bytes())
    except FileNotFoundError as exc:
        raise ConfigError(f"{path}: no such rotor file") from exc
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from exc
    return _rotor_from_text(text, file, str(path))


@functools.lru_cache(maxsize=32)
def _rotor_from_text(text: str, file: str, source_file: str) -> Rotor:
    """Parse and validate a rotor file's text.

    Memoised on the text: a Rotor is immutable, so loading an unchanged file again returns the
    same object and costs no YAML or unit parsing; an edited file is parsed anew.
    """
    try:
        # libyaml's safe loader when PyYAML has it (the same safe constructors, 10x faster)
        data = yaml.load(text, Loader=safe_loader())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise ConfigError(f"{file}: not valid YAML{where}: {problem}") from exc
    return rotor_from_mapping(data, file=file, source_file=source_file)


def rotor_from_mapping(data: Any, file: str = "<rotor>", source_file: str = "") -> Rotor:
    """Build a :class:`Rotor` from an already-parsed mapping (see :func:`load_rotor`)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{file}: the file must be a mapping of sections")
    known = {"name", "description", "materials", *_SECTIONS}
    for key in data:
        if key not in known:
            raise _fail(file, str(key), f"unknown section (known: {', '.join(sorted(known))})")
    for key in ("name", "description", "materials", *_SECTIONS):
        if key not in data:
            raise _fail(file, key, "missing")
    if not isinstance(data["name"], str) or not isinstance(data["description"], str):
        raise _fail(file, "name", "name and description must be strings")
    prov: dict[str, Parameter] = {}
    sections = {key: _load_dataclass(cls, data[key], file, key, prov)
                for key, cls in _SECTIONS.items()}
    raw_mat = data["materials"]
    if not isinstance(raw_mat, Mapping) or not raw_mat:
        raise _fail(file, "materials", "must be a non-empty mapping of materials")
    materials = {str(name): _load_dataclass(Material, spec, file, f"materials.{name}", prov)
                 for name, spec in raw_mat.items()}
    rotor = Rotor(name=data["name"], description=data["description"].strip(),
                  materials=MappingProxyType(materials), provenance=MappingProxyType(prov),
                  source_file=source_file, **sections)
    _cross_checks(rotor, file)
    return rotor


# --------------------------------------------------------------------------------------------
# Presentation
# --------------------------------------------------------------------------------------------

def parameter_table(rotor: Rotor) -> dict[str, Any]:
    """Nested mapping of every parameter as ``{"value", "unit", "source", "note"}`` (SI values).

    Bender layers appear as a list under ``bender.layers``.
    """
    out: dict[str, Any] = {"name": rotor.name, "description": rotor.description}
    for key, p in rotor.provenance.items():
        node: Any = out
        parts = key.replace("]", "").replace("[", ".[").split(".")
        for part, nxt in zip(parts[:-1], parts[1:], strict=True):
            if part.startswith("["):
                index = int(part[1:])
                while len(node) <= index:
                    node.append({})
                node = node[index]
            else:
                default: Any = [] if nxt.startswith("[") else {}
                node = node.setdefault(part, default)
        node[parts[-1]] = {"value": p.value, "unit": p.unit, "source": p.source,
                           "note": p.note}
    return out


def rotor_json_schema() -> dict[str, Any]:
    """JSON schema (draft 2020-12) of a rotor file, built from the dataclass metadata."""

    def leaf(f: dataclasses.Field) -> dict[str, Any]:
        kind = f.metadata["kind"]
        value: dict[str, Any] = {"quantity": {"type": "number"}, "int": {"type": "integer",
                                                                          "minimum": 1},
                                 "str": {"type": "string"}, "bool": {"type": "boolean"}}[kind]
        if f.metadata.get("choices"):
            value = {"enum": list(f.metadata["choices"])}
        if f.metadata.get("maximum") is not None:
            value = {**value, "maximum": f.metadata["maximum"]}
        extra = ({"default": {"value": f.metadata["default"]}}
                 if f.metadata.get("default") is not None else {})
        return {
            "type": "object",
            "description": f.metadata["doc"] + (f" [{f.metadata['unit']}]"
                                                if f.metadata["unit"] else ""),
            "required": ["value", "source", "note"],
            "additionalProperties": False,
            "properties": {"value": value, "unit": {"type": "string"},
                           "source": {"enum": list(SOURCES)},
                           "note": {"type": "string", "minLength": 1}},
            **extra,
        }

    def section(cls: type) -> dict[str, Any]:
        props: dict[str, Any] = {}
        for f in dataclasses.fields(cls):
            if f.metadata.get("kind") == "layers":
                props[f.name] = {"type": "array", "minItems": 1, "items": section(Layer)}
            else:
                props[f.name] = leaf(f)
        required = [f.name for f in dataclasses.fields(cls)
                    if f.metadata.get("default") is None]
        return {"type": "object", "description": (cls.__doc__ or "").strip().splitlines()[0],
                "required": required, "additionalProperties": False, "properties": props}

    props: dict[str, Any] = {"name": {"type": "string"}, "description": {"type": "string"}}
    props.update({key: section(cls) for key, cls in _SECTIONS.items()})
    props["materials"] = {"type": "object", "minProperties": 1,
                          "additionalProperties": section(Material)}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": "smartrotor rotor configuration", "type": "object",
            "required": list(props), "additionalProperties": False, "properties": props}
