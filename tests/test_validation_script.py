"""Tests of docs/scripts/validation.py: band logic, table structure, error handling.

The band tests use synthetic numbers against the rules stated in the script's own band table
(relative +-20 %, a stated range widened by 10 %, ...); no model output is hard-coded.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

from smartrotor.errors import InputError  # noqa: E402

SCRIPT = Path(__file__).resolve().parents[1] / "docs" / "scripts" / "validation.py"


@pytest.fixture(scope="module")
def val():
    spec = importlib.util.spec_from_file_location("_validation_script", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    yield mod
    sys.modules.pop(spec.name, None)


def test_declared_constants(val):
    # The bands the report promises (text of the band table) are the ones the code applies.
    assert val.REL_TOL == 0.20
    assert val.RANGE_MARGIN == 0.10
    assert "±20 %" in val.BAND_RATIONALE


@pytest.mark.parametrize(("value", "expected"), [
    (6.0, True), (7.19, True), (4.81, True), (7.21, False), (4.79, False),
    (math.nan, False), (math.inf, False), (None, None)])
def test_relative_band(val, value, expected):
    # +-20 % of a paper value of 6 deg (V2): [4.8, 7.2].
    assert val.judge(val.rel_band(6.0), value) is expected


def test_relative_band_negative_target(val):
    band = val.rel_band(-10.0)
    assert val.judge(band, -8.5) is True
    assert val.judge(band, -7.5) is False
    assert val.judge(band, 10.0) is False


@pytest.mark.parametrize(("value", "expected"), [
    (3.6, True), (3.59, False), (8.8, True), (8.81, False), (6.0, True)])
def test_range_band_with_margin(val, value, expected):
    # "+-4 to +-8 deg" widened by 10 % at each end: [3.6, 8.8].
    assert val.judge(val.range_band(4.0, 8.0), value) is expected


def test_min_max_true_bands(val):
    assert val.judge(val.Band("min", lo=0.85), 0.85) is True
    assert val.judge(val.Band("min", lo=0.85), 0.849) is False
    assert val.judge(val.Band("max", hi=2.3), -2.2) is True
    assert val.judge(val.Band("max", hi=2.3), 2.31) is False
    assert val.judge(val.Band("true"), False) is False
    assert val.judge(val.Band("true"), True) is True
    with pytest.raises(ValueError):
        val.judge(val.Band("nonsense"), 1.0)


def test_error_text(val):
    assert val.error_text(val.rel_band(4.0), 5.0) == "+25.0%"
    assert val.error_text(val.range_band(4.0, 8.0), 6.0) == "inside"
    assert val.error_text(val.range_band(4.0, 8.0), 3.0).endswith("below")
    assert val.error_text(val.Band("true"), True) == "—"


def test_row_verdict_and_table(val):
    rows = [
        val.Row("X1", "cond", "qty", "1 (paper)", 1.1, val.rel_band(1.0), "N"),
        val.Row("X1", "cond", "qty", "1 (paper)", 1.3, val.rel_band(1.0), "N"),
        val.Row("X2", "cond", "qty", "1 (paper)", None, val.rel_band(1.0), "N", error="boom"),
    ]
    assert [r.verdict for r in rows] == ["pass", "**FAIL**", "error"]
    assert val.summary(rows) == (1, 1, 1)
    table = val.markdown_table(rows).splitlines()
    assert table[0] == "| " + " | ".join(val.COLUMNS) + " |"
    assert len(table) == 2 + len(rows)
    for line in table[2:]:
        # every body row has one cell per column (escaped pipes do not split cells)
        assert line.replace("\\|", "").count("|") == len(val.COLUMNS) + 1


def test_failing_item_becomes_error_row(val):
    def broken(runner):
        """Z9: an item whose prediction raises."""
        raise RuntimeError("solver exploded")

    rows = val.run_items([broken], val.Runner(log=lambda s: None))
    assert len(rows) == 1
    assert rows[0].item == "Z9"
    assert rows[0].passed is None
    assert "solver exploded" in rows[0].error


def test_runner_records_errors_and_caches(val):
    runner = val.Runner(log=lambda s: None)
    with pytest.raises(InputError):
        runner.predict(rotor="froude", rpm=-1.0, excitation_hz=10.0)
    assert runner.records[-1]["error"]
    runner.predict(rotor="mach", rpm=0.0, excitation_hz=10.0, environment="vacuum")
    n = len(runner.records)
    runner.predict(rotor="mach", rpm=0.0, excitation_hz=10.0, environment="vacuum")
    assert len(runner.records) == n  # cached, not recomputed
    assert isinstance(runner.records[-1]["converged"], bool)


def test_one_item_end_to_end(val):
    # C4/C5 (blade modes, fast): the row's verdict must follow the declared band applied to the
    # row's own model value, and the rendered report contains the table header.
    runner = val.Runner(log=lambda s: None)
    rows = val.run_items([val.item_c4_c5], runner)
    assert [r.item for r in rows] == ["C4", "C5"]
    for r in rows:
        assert r.error == ""
        assert r.passed is val.judge(r.band, r.model)
        assert r.band.kind == "rel" and r.band.tol == val.REL_TOL
    text = val.render(rows, rows, runner, 0.1, "today")
    assert "| " + " | ".join(val.COLUMNS) + " |" in text
    assert "smartrotor version" in text


def test_readings_quote_the_paper(val):
    # V5 per active blade and V12 over 1-5/rev are justified by the paper's own sentences
    text = " ".join(val.READINGS.split())
    assert "The steady rotor thrust per blade at 6 deg collective is 6 lb" in text
    assert "in the 1-5/rev frequency range" in text and "optimum linkage arm length" in text


def test_runner_substitutes_a_rotor(val, froude):
    # a perturbed configuration reaches every prediction of an item through the runner
    soft = froude.with_values(**{"flap.load_effectiveness": 0.5})
    base = val.run_items([val.item_v2], val.Runner(log=lambda s: None))[0].model
    new = val.run_items([val.item_v2], val.Runner(log=lambda s: None,
                                                   rotors={"froude": soft}))[0].model
    assert new > base          # weaker aerodynamic hinge stiffness: larger flap amplitude


def test_sensitivity_block_is_kept_by_the_report(val, tmp_path):
    old = tmp_path / "v.md"
    old.write_text("# old\n\n<!-- sensitivity:begin -->\nTABLE\n<!-- sensitivity:end -->\n")
    text = val.keep_sensitivity("# new report\n", old)
    assert text.startswith("# new report") and "TABLE" in text
    assert text.count("<!-- sensitivity:begin -->") == 1
    assert val.keep_sensitivity("# new\n", tmp_path / "missing.md") == "# new\n"


def test_sensitivity_perturbation_and_splice():
    spec = importlib.util.spec_from_file_location(
        "_sensitivity_script", SCRIPT.parent / "sensitivity.py")
    sens = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = sens
    spec.loader.exec_module(sens)
    try:
        from smartrotor.config import load_rotor
        keys = [k for k, _, _ in sens.assumed_parameters("froude")]
        assert "flap.load_effectiveness" in keys and not any(k.startswith("analysis.")
                                                             for k in keys)
        base = load_rotor("froude")
        r = sens.perturbed("froude", "bender.layers[1].thickness", 1.2)
        assert r.bender.layers[1].thickness == pytest.approx(1.2 * base.bender.layers[1].thickness)
        assert r.bender.layers[0].thickness == base.bender.layers[0].thickness
        block = f"{sens.BEGIN}\nB\n{sens.END}"
        assert sens.splice("head\n", block).endswith(block + "\n")
        twice = sens.splice(sens.splice("head\n", block), block.replace("B", "C"))
        assert "C" in twice and "\nB\n" not in twice
    finally:
        sys.modules.pop(spec.name, None)


@pytest.fixture(scope="module")
def all_records(val):
    runner = val.Runner(log=lambda s: None)
    val.run_items(val.VALIDATION_ITEMS + val.CALIBRATION_ITEMS, runner)
    return runner.records


@pytest.mark.slow
def test_every_validation_prediction_is_stable(all_records):
    # issue 14: stability at every validation condition is a check of the model, not a
    # calibration (blade damping 1.5 %, literature value); reference: the eigenvalues of the
    # linear system and the Floquet check of the periodic orbit (Prediction.stable)
    unstable = [r["kwargs"] for r in all_records if r.get("stable") is not True]
    assert not unstable, unstable
    assert not [r for r in all_records if r["error"]]


@pytest.mark.slow
def test_every_validation_prediction_converges(all_records):
    # issue 14: every prediction of the validation script converged (the FET refinement's own
    # criterion, first harmonic of the flap to 1e-3 between successive meshes).  The last one
    # to converge, Mach 2000 rpm 5/rev with a 40-mil arm, refines to 512 elements: its brief
    # stick at each reversal converges at first order (changes -2.5e-3, +1.2e-3, +6.6e-4 from
    # 64 to 512 elements)
    failed = [r["kwargs"] for r in all_records if r["converged"] is not True]
    assert not failed, failed
