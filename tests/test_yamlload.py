"""The YAML loader (smartrotor.yamlload): PyYAML's safe loader with YAML 1.2's numbers.

Reference: the YAML 1.2 core schema's int and float patterns (decimal integers; an exponent needs
no decimal point) and Python's int() and float(); everything else as PyYAML's SafeLoader reads it.
"""

import pytest
import yaml

from smartrotor.yamlload import safe_loader

TEXT = "a: 1e-3\nb: 5E+2\nc: 42\nd: 1.5\ne: -3e2\nf: '1e3'\ng: 2e\nh: 1.0e+3\ni: 0x1F\nj: yes\n"
#: YAML 1.1 (PyYAML) reads these as other numbers: sexagesimal 6001 and 181, octal 8, hex 16,
#: 1000; YAML 1.2 as a string (refused by the schemas) or a decimal
OLD_NUMBERS = "a: 100:1\nb: 3:1\nc: 010\nd: 0x10\ne: 1_000\nf: -0o7\ng: 190:20:30.15\n"


@pytest.mark.parametrize("fast", [True, False])
def test_exponent_floats_and_everything_else_unchanged(fast):
    data = yaml.load(TEXT, Loader=safe_loader(fast))
    assert data == {"a": 1e-3, "b": 500.0, "c": 42, "d": 1.5, "e": -300.0, "f": "1e3",
                    "g": "2e", "h": 1000.0, "i": "0x1F", "j": True}
    assert isinstance(data["c"], int) and isinstance(data["a"], float)
    plain = yaml.safe_load(TEXT)
    assert {k: v for k, v in plain.items() if k not in "abei"} == {
        k: v for k, v in data.items() if k not in "abei"}
    assert plain["a"] == "1e-3"          # what PyYAML alone gives (the reason for the loader)


def test_loader_stays_safe():
    with pytest.raises(yaml.YAMLError):
        yaml.load("x: !!python/object/apply:os.system ['true']", Loader=safe_loader())


@pytest.mark.parametrize("fast", [True, False])
def test_yaml_11_numbers_people_do_not_mean_are_not_numbers(fast):
    data = yaml.load(OLD_NUMBERS, Loader=safe_loader(fast))
    assert data == {"a": "100:1", "b": "3:1", "c": 10, "d": "0x10", "e": "1_000", "f": "-0o7",
                    "g": "190:20:30.15"}
    assert yaml.safe_load(OLD_NUMBERS)["a"] == 6001          # PyYAML alone


@pytest.mark.parametrize("fast", [True, False])
def test_floats_of_yaml_12_and_explicit_tags(fast):
    data = yaml.load("a: .5\nb: 2.\nc: -.inf\nd: .NaN\ne: !!float 3\nf: +4\ng: 1E3\n",
                     Loader=safe_loader(fast))
    assert data["a"] == 0.5 and data["b"] == 2.0 and data["c"] == float("-inf")
    assert data["d"] != data["d"] and data["e"] == 3.0 and data["f"] == 4 and data["g"] == 1000.0
    with pytest.raises(yaml.YAMLError, match="not a decimal integer"):
        yaml.load("a: !!int 0x10\n", Loader=safe_loader(fast))
