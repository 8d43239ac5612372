"""Bad input: a clear error naming the file and what is missing, partial results, not ok."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest

from eaxle_analysis.analyze import analyze
from eaxle_analysis.metrics import evaluate
from eaxle_analysis.run import load_run
from eaxle_analysis.runinfo import parse_parameters, run_info

from .conftest import S1_MODE1, S2_MODE1, Runs
from .synthetic import (
    T_0,
    escape_scenario,
    escape_trajectory,
    parameters_yaml,
    record,
    window_scenario,
    window_trajectory,
)


def test_truncated_bag_gives_partial_results_and_an_error(runs: Runs, tmp_path: Path) -> None:
    cut = tmp_path / "cut"
    shutil.copytree(runs.s1_long, cut)
    (mcap,) = cut.glob("*.mcap")
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) * 3 // 4])
    result = analyze([cut, runs.s1_mode2b], tmp_path / "out", torsional=False)
    assert not result.ok
    assert any(str(cut) in e and "truncated" in e for e in result.errors)
    first = result.results[0].metrics
    assert first is not None and first.escape is not None
    # the escape (0.405 s) and the peak (0.2 s) lie in the readable first chunk
    assert first.escape.escape_time == pytest.approx(1.5 / S1_MODE1["accel"])
    assert first.escape.peak_high_mu_torque == pytest.approx(S1_MODE1["peak"])
    second = result.results[1]
    assert second.errors == ()  # the sound run is untouched
    assert (tmp_path / "out" / "metrics.json").exists() and (tmp_path / "out" / "report.html").exists()


def test_missing_topic_is_named(tmp_path: Path) -> None:
    no_tv = dataclasses.replace(window_trajectory(**S2_MODE1), tv=None)
    path = record(tmp_path / "notv", no_tv, 1.0, window_scenario())
    m = evaluate(load_run(path))
    assert m.window is None
    (err,) = [e for e in m.errors if "Scenario II" in e]
    assert str(path) in err and "/eaxle/tv_status" in err
    assert m.envelope is not None  # the rest is sound and computed


def test_unknown_scenario(tmp_path: Path) -> None:
    no_params = record(tmp_path / "noparams", escape_trajectory(**S1_MODE1), 0.2, None, custom={"eaxle.scenario": "x9"})
    m = evaluate(load_run(no_params))
    assert m.kind is None and m.escape is None and m.window is None
    assert any("unknown scenario 'x9'" in e and "no scenario.* parameters" in e for e in m.errors)
    neither = {**escape_scenario("odd"), "escape_speed": 0.0, "eval_end": 0.0}
    m2 = evaluate(load_run(record(tmp_path / "neither", escape_trajectory(**S1_MODE1), 0.2, neither)))
    assert any("unknown scenario 'odd'" in e and "neither" in e for e in m2.errors)
    assert m2.envelope is not None


def test_empty_window(tmp_path: Path) -> None:
    late = window_scenario(window=(5.0, 6.0))
    path = record(tmp_path / "late", window_trajectory(**S2_MODE1), 1.0, late)
    m = evaluate(load_run(path))
    assert m.window is None
    (err,) = [e for e in m.errors if "Scenario II" in e]
    assert str(path) in err and "t ∈ [5, 6] s holds no" in err and "t ∈ [0.001, 1.000] s" in err


def test_unreadable_run_is_reported_beside_sound_ones(runs: Runs, tmp_path: Path) -> None:
    result = analyze([tmp_path / "nothing", runs.s2_mode1], tmp_path / "out", torsional=False)
    assert not result.ok
    assert result.results[0].run is None and "no such file" in (result.results[0].read_error or "")
    assert result.results[1].metrics is not None and result.results[1].metrics.window is not None


def test_parameters_in_either_place_and_bad_ones() -> None:
    scen = window_scenario()
    for where in ("sim", "/**"):
        info = run_info({"eaxle.parameters": parameters_yaml(scen, axle_node=where)}, "bag")
        assert info.axle_from_bag and info.problems == ()
        assert info.axle.t0 == pytest.approx(T_0)
        assert info.scenario.window == (0.6, 0.9) and info.scenario.offset == pytest.approx(0.1)
    bad = run_info({"eaxle.parameters": "sim: [unclosed"}, "bag7")
    assert not bad.axle_from_bag and any(p.startswith("bag7:") and "YAML" in p for p in bad.problems)
    none = run_info({}, "bag8")
    assert none.scenario.kind is None and any("eaxle.parameters" in p for p in none.problems)
    with pytest.raises(ValueError, match="no ros__parameters"):
        parse_parameters("sim: {scenario: {}}")
