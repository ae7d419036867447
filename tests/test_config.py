"""Rotor configurations: loading, provenance and every kind of configuration error.

References: the paper's stated data (Koratkar & Chopra 2000, sec. IV.A and Table 1), copied here
with their source; unit definitions are exact.
"""

import copy
import json
from pathlib import Path

import jsonschema
import pytest
import yaml

from smartrotor.cli.main import main
from smartrotor.config import (
    SOURCES,
    load_rotor,
    parameter_table,
    rotor_directory,
    rotor_from_mapping,
    rotor_json_schema,
)
from smartrotor.errors import ConfigError

ROTORS = ("froude", "mach")


@pytest.fixture(scope="module")
def raw():
    return {n: yaml.safe_load((rotor_directory() / f"{n}.yaml").read_text()) for n in ROTORS}


@pytest.mark.parametrize("name", ROTORS)
def test_bundled_rotors_load_with_provenance(name):
    rotor = load_rotor(name)
    assert len(rotor.provenance) >= 30
    sources = {p.source for p in rotor.provenance.values()}
    assert {"paper", "assumed"} <= sources <= set(SOURCES) | {"override"}
    assert all(p.note for p in rotor.provenance.values())


def test_paper_values_converted_to_si():
    # Paper sec. IV.A: 6-ft diameter, 900 rpm, 54-mil arm, flap 3.75 g with c.g. 0.2 in aft, 0.95R
    f = load_rotor("froude")
    assert f.rotor.radius == pytest.approx(0.9144)
    assert f.rotor.operating_speed == pytest.approx(94.2478, rel=1e-5)
    assert f.bender.linkage_arm == pytest.approx(1.3716e-3)
    assert f.flap.mass == pytest.approx(3.75e-3)
    assert f.flap.cg_aft_of_hinge == pytest.approx(5.08e-3)
    assert f.flap_radius == pytest.approx(0.95 * 0.9144)
    # Table 1: 2050 rpm and R = 3 ft.  (Table 1's tip speed of 675 ft/s is inconsistent with these
    # two: 2050 rpm x 3 ft gives 644 ft/s; see docs/configuration.md.)
    m = load_rotor("mach")
    assert m.rotor.operating_speed == pytest.approx(2050 * 2 * 3.141592653589793 / 60)
    assert m.rotor.operating_speed * m.rotor.radius == pytest.approx(644.0 * 0.3048, rel=1e-3)
    assert m.flap.span == pytest.approx(0.04445)
    assert m.flap_chord == pytest.approx(0.6 * 0.0254)
    assert len(m.bender.layers) == 8
    # sec. V.C: 140 V against the polarization on a 7.5-mil sheet
    assert m.materials["pzt5h"].depoling_field * m.bender.layers[0].thickness == pytest.approx(140)


@pytest.mark.parametrize("name", ROTORS)
def test_json_schema_accepts_bundled_files(raw, name):
    jsonschema.validate(raw[name], rotor_json_schema())


def test_committed_schema_file_is_current():
    committed = json.loads(Path("workflow/schemas/rotor.schema.json").read_text())
    assert committed == rotor_json_schema(), "regenerate with `smartrotor config schema`"


def _broken(raw, edit):
    data = copy.deepcopy(raw["froude"])
    edit(data)
    return data


@pytest.mark.parametrize(
    ("edit", "key", "phrase"),
    [
        (lambda d: d["rotor"].pop("radius"), "rotor.radius", "missing"),
        (lambda d: d["rotor"]["radius"].update(value=-3.0), "rotor.radius", "must be > 0"),
        (lambda d: d["rotor"]["radius"].update(unit="kg"), "rotor.radius", "wrong dimension"),
        (lambda d: d["rotor"]["radius"].update(unit="parsecz"), "rotor.radius", "unknown unit"),
        (lambda d: d["rotor"]["radius"].pop("unit"), "rotor.radius", "missing 'unit'"),
        (lambda d: d["rotor"]["radius"].update(value="big"), "rotor.radius", "must be a number"),
        (lambda d: d["rotor"]["radius"].update(source="guess"), "rotor.radius", "not one of"),
        (lambda d: d["rotor"]["radius"].pop("source"), "rotor.radius", "missing 'source'"),
        (lambda d: d["rotor"]["radius"].pop("note"), "rotor.radius", "missing 'note'"),
        (lambda d: d["rotor"].update(radius=3.0), "rotor.radius", "must be a mapping"),
        (lambda d: d["rotor"].update(radiuss=d["rotor"]["radius"]), "rotor.radiuss",
         "unknown parameter"),
        (lambda d: d["rotor"]["n_blades"].update(value=2.5), "rotor.n_blades", "whole number"),
        (lambda d: d["bender"]["linkage_arm"].update(value=0), "bender.linkage_arm",
         "must be > 0"),
        (lambda d: d["bender"]["layers"][2]["thickness"].update(value=-7.5),
         "bender.layers[2].thickness", "must be > 0"),
        (lambda d: d["bender"]["layers"][0]["side"].update(value="left"),
         "bender.layers[0].side", "not one of"),
        (lambda d: d["flap"]["chord_ratio"].update(value=1.2), "flap.chord_ratio",
         "strictly between 0 and 1"),
        (lambda d: d["damping"]["actuator_modal_damping"].update(value=1.5),
         "damping.actuator_modal_damping", "damping ratio"),
        (lambda d: d["friction"]["bearing_installed"].update(value="no"),
         "friction.bearing_installed", "true or false"),
        (lambda d: d["flap"]["hinge_tube_outer_radius"].update(value=0.1),
         "flap.hinge_tube_outer_radius", "must be larger"),
        (lambda d: d["flap"]["inertia_about_hinge"].update(value=1e-9),
         "flap.inertia_about_hinge", "parallel-axis"),
        (lambda d: d["rotor"]["root_cutout"].update(value=40.0), "rotor.root_cutout",
         "smaller than rotor.radius"),
        (lambda d: d.pop("flap"), "flap", "missing"),
        (lambda d: d.update(extras={}), "extras", "unknown section"),
        (lambda d: d["materials"]["pzt5h"]["d31"].update(value=0.0),
         "bender.layers[0].material", "not piezoelectric"),
        # found by fuzzing: an angle without its unit was read in radians, a ratio in degrees
        # as radians, Hz as rad/s; a count of 1e8 time elements stopped the run (MemoryError)
        (lambda d: d["rotor"]["twist"].update(value=1.0, unit=""), "rotor.twist",
         "not taken as radians"),
        (lambda d: d["flap"]["chord_ratio"].update(value=20, unit="deg"), "flap.chord_ratio",
         "has an angle"),
        (lambda d: d["rotor"]["operating_speed"].update(value=15, unit="Hz"),
         "rotor.operating_speed", "Hz counts cycles"),
        (lambda d: d["analysis"]["n_time_elements"].update(value=100_000_000),
         "analysis.n_time_elements", "at most 512"),
        (lambda d: d["rotor"]["n_blades"].update(value=1_000_000), "rotor.n_blades",
         "at most 12"),
    ],
)
def test_configuration_errors_name_the_key(raw, edit, key, phrase):
    with pytest.raises(ConfigError) as info:
        rotor_from_mapping(_broken(raw, edit), file="froude.yaml")
    message = str(info.value)
    assert message.startswith(f"froude.yaml: {key}:"), message
    assert phrase in message
    assert "\n" not in message


def test_malformed_yaml_file_is_reported_with_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("rotor:\n  radius: {value: 3, unit: ft\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: not valid YAML at line"):
        load_rotor(bad)


def test_missing_file_and_unknown_name():
    with pytest.raises(ConfigError, match="no such rotor file"):
        load_rotor("does/not/exist.yaml")
    with pytest.raises(ConfigError, match="unknown rotor 'apache'"):
        load_rotor("apache")


def test_override_records_provenance():
    rotor = load_rotor("mach").with_values(**{"bender.linkage_arm": 2.5e-3})
    assert rotor.bender.linkage_arm == 2.5e-3
    assert rotor.provenance["bender.linkage_arm"].source == "override"


def test_parameter_table_leaves(raw):
    table = parameter_table(load_rotor("mach"))
    assert table["rotor"]["radius"]["unit"] == "m"
    assert table["bender"]["layers"][7]["thickness"]["source"] == "paper"
    assert set(table["flap"]["mass"]) >= {"value", "unit", "source"}


def test_cli_config_show_json(capsys):
    assert main(["config", "show", "--rotor", "froude", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    leaves = []

    def walk(node):
        if isinstance(node, dict) and "value" in node:
            leaves.append(node)
        elif isinstance(node, dict):
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(data)
    assert len(leaves) >= 30
    assert all(set(leaf) >= {"value", "unit", "source"} for leaf in leaves)


def test_cli_config_error_is_one_line(tmp_path, capsys):
    data = yaml.safe_load((rotor_directory() / "froude.yaml").read_text())
    data["bender"]["linkage_arm"]["value"] = 0
    path = tmp_path / "r.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["config", "show", "--rotor", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "bender.linkage_arm" in err


def test_loading_an_unchanged_file_returns_the_same_rotor_and_an_edited_one_is_reparsed(
        tmp_path):
    # load_rotor is memoised on the file's text (a Rotor is immutable)
    src = Path(load_rotor("mach").source_file).read_text(encoding="utf-8")
    path = tmp_path / "mine.yaml"
    path.write_text(src, encoding="utf-8")
    a, b = load_rotor(path), load_rotor(path)
    assert a is b
    path.write_text(src.replace("rated_voltage_rms: {value: 95", "rated_voltage_rms: {value: 90"),
                    encoding="utf-8")
    c = load_rotor(path)
    assert c is not a and c.drive.rated_voltage_rms == pytest.approx(90.0)


def test_shared_rotor_mappings_are_read_only():
    # load_rotor returns the same object for an unchanged file, so its mappings cannot be
    # mutated in place (that would change every later load); with_values makes a new Rotor
    rotor = load_rotor("mach")
    with pytest.raises(TypeError):
        rotor.materials["pzt5h"] = None
    with pytest.raises(TypeError):
        rotor.provenance["drive.rated_voltage_rms"] = None
    changed = rotor.with_values(**{"drive.rated_voltage_rms": 90.0})
    assert changed.provenance["drive.rated_voltage_rms"].source == "override"
    assert load_rotor("mach").provenance["drive.rated_voltage_rms"].source == "paper"


def test_a_switch_added_later_takes_its_default_when_the_file_lacks_it(raw):
    # analysis.flap_span_loads came after rotor files were written: a file without it loads,
    # with the strip-theory default and a note saying it was not in the file
    data = copy.deepcopy(raw["froude"])
    del data["analysis"]["flap_span_loads"]
    rotor = rotor_from_mapping(data, file="old.yaml")
    assert rotor.analysis.flap_span_loads == "strip"
    prov = rotor.provenance["analysis.flap_span_loads"]
    assert prov.source == "assumed" and "not in the rotor file" in prov.note
    assert "flap_span_loads" not in rotor_json_schema()["properties"]["analysis"]["required"]
    jsonschema.validate(data, rotor_json_schema())
    data["analysis"]["flap_span_loads"] = {"value": "panels", "source": "assumed", "note": "x"}
    with pytest.raises(ConfigError, match="analysis.flap_span_loads"):
        rotor_from_mapping(data, file="bad.yaml")
