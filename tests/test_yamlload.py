"""The YAML loader (smartrotor.yamlload): PyYAML's safe loader reading 1e-3 as a number.

Reference: the YAML 1.2 core schema's float pattern (an exponent needs no decimal point) and
Python's float(); everything else as PyYAML's SafeLoader reads it.
"""

import pytest
import yaml

from smartrotor.yamlload import safe_loader

TEXT = "a: 1e-3\nb: 5E+2\nc: 42\nd: 1.5\ne: -3e2\nf: '1e3'\ng: 2e\nh: 1.0e+3\ni: 0x1F\nj: yes\n"


@pytest.mark.parametrize("fast", [True, False])
def test_exponent_floats_and_everything_else_unchanged(fast):
    data = yaml.load(TEXT, Loader=safe_loader(fast))
    assert data == {"a": 1e-3, "b": 500.0, "c": 42, "d": 1.5, "e": -300.0, "f": "1e3",
                    "g": "2e", "h": 1000.0, "i": 31, "j": True}
    assert isinstance(data["c"], int) and isinstance(data["a"], float)
    plain = yaml.safe_load(TEXT)
    assert {k: v for k, v in plain.items() if k not in "abe"} == {
        k: v for k, v in data.items() if k not in "abe"}
    assert plain["a"] == "1e-3"          # what PyYAML alone gives (the reason for the loader)


def test_loader_stays_safe():
    with pytest.raises(yaml.YAMLError):
        yaml.load("x: !!python/object/apply:os.system ['true']", Loader=safe_loader())
