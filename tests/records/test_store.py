"""HDF5 store and atomic writes."""

import numpy as np
import pytest

from smartrotor.records.store import atomic_write, read_record_h5, write_json, write_record_h5


def test_h5_roundtrip(tmp_path):
    path = tmp_path / "r.h5"
    write_record_h5(path, {"flap": (np.arange(5.0), "radian")},
                    {"run_id": "x", "quality_flags": [{"code": "c"}], "none": None})
    ch, attrs = read_record_h5(path)
    assert np.array_equal(ch["flap"][0], np.arange(5.0)) and ch["flap"][1] == "radian"
    assert attrs["run_id"] == "x" and attrs["quality_flags"] == '[{"code": "c"}]'


def test_atomic_write_keeps_old_file_on_failure(tmp_path):
    path = tmp_path / "a.json"
    write_json(path, {"a": 1.0, "b": float("nan")})
    assert path.read_text().strip().endswith("}") and "null" in path.read_text()

    def boom(tmp):
        open(tmp, "w").write("partial")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(path, boom)
    assert '"a": 1.0' in path.read_text()
    assert [p.name for p in tmp_path.iterdir()] == ["a.json"]
