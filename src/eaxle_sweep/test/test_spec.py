"""Sweep specs: the points a spec stands for, their keys, and one-line errors for bad specs."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from eaxle_model.axle import load_axle
from eaxle_params.schema import ParameterError, flatten
from eaxle_sweep import spec

AXLE = flatten(load_axle())
CATALOG: dict[str, dict[str, Any]] = {
    "sim": {
        "vehicle.mass": 275.0,
        "substeps": 4,
        "scenario.mu": [3.2, 0.1, 3.2, 0.1],
        "scenario.escape_speed": 1.5,
        "scenario.initial_speed": 0.0,
        "scenario.target_speed": 0.0,
        "scenario.steer_kind": "none",
        "scenario.park_request": False,
        **{f"axle.{k}": v for k, v in AXLE.items()},
    },
    "supervisor": {"forced_mode": "auto", "forced_clutch": "auto"},
    "allocator": {"yaw_control.kp": 1000.0, "report_solve_time": True},
    "axle": AXLE,
}


def expand(tmp_path: Path, doc: dict[str, Any], version: str = "v1") -> list[spec.Point]:
    scenario = tmp_path / "scenario.yaml"
    if not scenario.exists():
        scenario.write_text("sim:\n  ros__parameters:\n    scenario: {name: s}\n")
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return spec.points(spec.load(path), lambda name: scenario, lambda p, via_can: CATALOG, version)


def test_grid_is_every_combination_with_modes_innermost_and_clutches_only_for_coupled_modes(tmp_path: Path) -> None:
    pts = expand(tmp_path, {
        "scenarios": "s", "modes": ["1", "2B"], "clutch": ["C1", "C2"],
        "grid": {"sim.vehicle.mass": [250, 300], "sim.scenario.escape_speed": {"linspace": [1.0, 2.0, 3]}},
    })  # fmt: skip
    assert len(pts) == 2 * 3 * (1 + 2)
    assert [(p.mode, p.clutch) for p in pts[:3]] == [("1", None), ("2B", "C1"), ("2B", "C2")]
    assert [dict(p.values) for p in pts[::3]] == [
        {"sim.vehicle.mass": m, "sim.scenario.escape_speed": v} for m in (250.0, 300.0) for v in (1.0, 1.5, 2.0)
    ]
    # an integer given for a double parameter is a double, as ROS 2 needs it
    assert all(isinstance(dict(p.parameters)["sim.vehicle.mass"], float) for p in pts)
    assert len({p.key for p in pts}) == len(pts)


def test_an_index_axis_sets_only_those_elements_and_tied_parameters_follow(tmp_path: Path) -> None:
    pts = expand(tmp_path, {
        "scenarios": "s", "modes": "1",
        "grid": {"sim.scenario.mu[0,2]": [2.0, 3.0],
                 "sim.scenario.initial_speed": {"values": [20.0], "with": ["sim.scenario.target_speed"]}},
        "set": {"sim.scenario.mu[1]": 0.2},
    })  # fmt: skip
    params = [dict(p.parameters) for p in pts]
    assert [p["sim.scenario.mu"] for p in params] == [[2.0, 0.2, 2.0, 0.1], [3.0, 0.2, 3.0, 0.1]]
    assert all(p["sim.scenario.target_speed"] == p["sim.scenario.initial_speed"] == 20.0 for p in params)
    assert dict(pts[0].values) == {"sim.scenario.mu[0,2]": 2.0, "sim.scenario.initial_speed": 20.0}


def test_a_tooth_set_sets_the_axle_of_every_node_and_is_shown_as_text(tmp_path: Path) -> None:
    (p,) = expand(tmp_path, {"scenarios": "s", "grid": {"axle.teeth": [[19, 110, 85, 44, 20, 73, 85]]}})
    assert dict(p.values) == {"axle.teeth": "19,110,85,44,20,73,85"}
    assert p.axle() == {"teeth.z_s": 19, "teeth.z_rd": 110, "teeth.z_ro": 85, "teeth.z_pd": 44,
                        "teeth.z_po": 20, "teeth.z_p": 73, "teeth.z_f": 85}  # fmt: skip
    assert p.overrides() == {}


def test_latin_hypercube_puts_one_sample_in_each_stratum_of_every_range_and_is_seeded(tmp_path: Path) -> None:
    doc: dict[str, Any] = {"scenarios": "s", "sample": {"method": "lhs", "count": 8, "seed": 3,
           "ranges": {"sim.vehicle.mass": [200.0, 360.0], "allocator.yaw_control.kp": [500.0, 1500.0],
                      "sim.substeps": [1, 8]}}}  # fmt: skip
    pts = expand(tmp_path, doc)
    assert len(pts) == 8
    for name, (low, high) in (("sim.vehicle.mass", (200.0, 360.0)), ("allocator.yaw_control.kp", (500.0, 1500.0))):
        x = np.array([dict(p.values)[name] for p in pts])
        strata = np.floor((x - low) / (high - low) * 8).astype(int)
        assert sorted(strata) == list(range(8)), (name, x)
    assert all(isinstance(dict(p.parameters)["sim.substeps"], int) for p in pts)  # integers stay integers
    assert [p.key for p in expand(tmp_path, doc)] == [p.key for p in pts]
    other = expand(tmp_path, {**doc, "sample": {**doc["sample"], "seed": 4}})
    assert [p.values for p in other] != [p.values for p in pts]


def test_random_samples_lie_in_their_ranges_and_combine_with_every_grid_point(tmp_path: Path) -> None:
    pts = expand(tmp_path, {
        "scenarios": "s", "grid": {"sim.scenario.escape_speed": [1.0, 2.0]},
        "sample": {"method": "random", "count": 5, "seed": 1, "ranges": {"sim.vehicle.mass": [250.0, 300.0]}},
    })  # fmt: skip
    assert len(pts) == 10
    masses = [dict(p.values)["sim.vehicle.mass"] for p in pts]
    assert all(250.0 <= m <= 300.0 for m in masses)
    assert masses[:5] == masses[5:]  # the same samples at each grid point


def test_scenario_entries_carry_their_own_modes(tmp_path: Path) -> None:
    pts = expand(tmp_path, {"scenarios": [{"name": "a", "modes": ["1", "2B"]}, {"name": "b", "modes": ["2A"]}],
                            "clutch": "C1"})  # fmt: skip
    assert [(p.mode, p.clutch) for p in pts] == [("1", None), ("2B", "C1"), ("2A", "C1")]


def test_keys_change_with_what_the_run_depends_on_and_nothing_else(tmp_path: Path) -> None:
    doc = {"scenarios": "s", "modes": ["1", "2B"], "grid": {"sim.vehicle.mass": [250.0, 300.0]}}
    base = {(p.mode, dict(p.values)["sim.vehicle.mass"]): p.key for p in expand(tmp_path, doc)}
    renamed = {(p.mode, dict(p.values)["sim.vehicle.mass"]): p.key for p in expand(tmp_path, {**doc, "name": "x"})}
    assert renamed == base
    grown = expand(tmp_path, {**doc, "grid": {"sim.vehicle.mass": [250.0, 275.0, 300.0]}})
    assert set(base.values()) < {p.key for p in grown}  # extending a grid keeps the finished points
    assert not set(base.values()) & {p.key for p in expand(tmp_path, doc, version="v2")}
    assert not set(base.values()) & {p.key for p in expand(tmp_path, {**doc, "duration": 1.0})}
    (tmp_path / "scenario.yaml").write_text("sim:\n  ros__parameters:\n    scenario: {name: changed}\n")
    assert not set(base.values()) & {p.key for p in expand(tmp_path, doc)}


GRID = {"sim.vehicle.mass": [250.0, 300.0], "sim.scenario.mu[0,2]": [2.8, 3.6]}
MAP = {"x": "sim.vehicle.mass", "metric": "escape.escape_time"}


def test_the_report_block_declares_maps_and_claims_and_survives_sweep_json(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump({"scenarios": "s", "modes": ["1", "2B"], "grid": GRID, "report": [
        {"x": "sim.scenario.mu[0,2]", "y": "sim.vehicle.mass", "metric": "escape.escape_time", "ratio": "1/2B",
         "claims": [">= 1", {"threshold": "≥ 1.8", "says": "the paper's 2.3x within 20 %"}]},
        {"title": "ΔT_w", "x": "design.lambda", "metric": "clutch.C1.peak_abs_torque", "claims": ["< 40"]},
    ]}, allow_unicode=True))  # fmt: skip
    s = spec.load(path)
    ratio, torque = s.report
    assert (ratio.x, ratio.y, ratio.metric, ratio.ratio) == ("sim.scenario.mu[0,2]", "sim.vehicle.mass",
                                                              "escape.escape_time", ("1", "2B"))  # fmt: skip
    assert ratio.title == "escape.escape_time, Mode 1 / Mode 2B"
    low, paper = ratio.claims
    assert (low.op, low.threshold, paper.op, paper.threshold) == (">=", 1.0, ">=", 1.8)
    assert paper.says == "the paper's 2.3x within 20 %"
    assert [paper.holds(v) for v in (1.79, 1.8, 2.3, float("nan"))] == [False, True, True, False]
    (below,) = torque.claims
    assert [below.holds(v) for v in (39.9, 40.0)] == [True, False] and below.text == "< 40"
    # written into sweep.json as JSON, read back with the same checks, to the same maps
    again = spec.parse_report([m.as_json() for m in s.report], [a.name for a in s.axes], s.modes,
                              lambda k, w: spec.SpecError(f"{k}: {w}"))  # fmt: skip
    assert again == s.report


BAD_SPECS: list[tuple[str, Any, str]] = [
    ("not a map", [1, 2], "a sweep spec is a map"),
    ("unknown top key", {"scenarios": "s", "grids": {}}, "grids: unknown key; allowed: name,"),
    ("no scenario", {"modes": "1"}, "scenarios: missing"),
    ("bad mode", {"scenarios": "s", "modes": ["1", "2C"]}, "modes: '2C' is not a mode; allowed: auto, 1, 2A, 2B, 3"),
    ("bad clutch", {"scenarios": "s", "clutch": "C3"}, "clutch: 'C3' is not a clutch; allowed: C1, C2"),
    ("bad duration", {"scenarios": "s", "duration": -1}, "duration: -1: a positive number"),
    ("unknown node", {"scenarios": "s", "grid": {"simulator.vehicle.mass": [1.0]}},
     "grid: simulator.vehicle.mass: unknown node 'simulator'; allowed: sim, supervisor, allocator, axle"),
    ("unknown parameter", {"scenarios": "s", "grid": {"sim.vehicle.mas": [1.0]}},
     "grid: sim.vehicle.mas: node 'sim' has no parameter 'vehicle.mas' (did you mean sim.vehicle.mass?)"),
    ("unknown axle parameter", {"scenarios": "s", "set": {"axle.motor.tmax": 20.0}},
     "set: axle.motor.tmax: node 'axle' has no parameter 'motor.tmax' (did you mean axle.motor.t_max?)"),
    ("not NODE.PARAM", {"scenarios": "s", "grid": {"mass": [1.0]}}, "grid: mass: 'mass' is not NODE.PARAM"),
    ("reserved", {"scenarios": "s", "grid": {"supervisor.forced_mode": ["1"]}},
     "grid: supervisor.forced_mode: supervisor.forced_mode is set by the spec's 'modes'"),
    ("wrong type", {"scenarios": "s", "grid": {"sim.vehicle.mass": ["heavy"]}},
     "grid: sim.vehicle.mass: 'heavy': the parameter is a number"),
    ("fractional integer", {"scenarios": "s", "grid": {"sim.substeps": [2.5]}},
     "grid: sim.substeps: 2.5: the parameter is an integer"),
    ("bool parameter", {"scenarios": "s", "set": {"allocator.report_solve_time": 0}},
     "set: allocator.report_solve_time: 0: the parameter is a bool"),
    ("index of a scalar", {"scenarios": "s", "grid": {"sim.vehicle.mass[0]": [1.0]}},
     "grid: sim.vehicle.mass[0]: sim.vehicle.mass is not a list; drop the [index]"),
    ("index out of range", {"scenarios": "s", "grid": {"sim.scenario.mu[4]": [1.0]}},
     "grid: sim.scenario.mu[4]: index 4 is outside sim.scenario.mu, a list of 4"),
    ("empty values", {"scenarios": "s", "grid": {"sim.vehicle.mass": []}},
     "grid: sim.vehicle.mass: values: a non-empty"),
    ("bad linspace", {"scenarios": "s", "grid": {"sim.vehicle.mass": {"linspace": [1.0, 2.0]}}},
     "grid: sim.vehicle.mass: linspace: [1.0, 2.0]: give [start, stop, count]"),
    ("scalar axis", {"scenarios": "s", "grid": {"sim.vehicle.mass": 275.0}},
     "grid: sim.vehicle.mass: 275.0: give [values]"),
    ("bad tooth set", {"scenarios": "s", "grid": {"axle.teeth": ["30,111,87"]}},
     "grid: axle.teeth: '30,111,87': give seven tooth numbers"),
    ("impossible tooth set", {"scenarios": "s", "grid": {"axle.teeth": [[30, 30, 87, 39, 18, 34, 62]]}},
     "grid: axle.teeth: z_rd = 30 must exceed z_pd = 39"),
    ("bad sample method", {"scenarios": "s", "sample": {"method": "sobol", "count": 2, "ranges": {}}},
     "sample: method: 'sobol'; allowed: lhs, random"),
    ("bad sample count", {"scenarios": "s", "sample": {"count": 0, "ranges": {"sim.vehicle.mass": [1.0, 2.0]}}},
     "sample: count: 0: an integer ≥ 1"),
    ("bad range", {"scenarios": "s", "sample": {"count": 2, "ranges": {"sim.vehicle.mass": [3.0, 2.0]}}},
     "sample: ranges: sim.vehicle.mass: [3.0, 2.0]: give [low, high] with low < high"),
    ("unknown sampled parameter", {"scenarios": "s", "sample": {"count": 2, "ranges": {"sim.mass": [1.0, 2.0]}}},
     "sample: ranges: sim.mass: node 'sim' has no parameter 'mass'"),
    ("bad tie", {"scenarios": "s", "grid": {"sim.vehicle.mass": {"values": [1.0], "with": ["sim.nope"]}}},
     "grid: sim.vehicle.mass: node 'sim' has no parameter 'nope'"),
    ("bad scenario entry", {"scenarios": [{"file": "x"}]}, "scenarios[0]: {'file': 'x'}: a scenario name or file"),
    ("report not a list", {"scenarios": "s", "report": {"x": "sim.vehicle.mass"}}, "report: a list of maps"),
    ("report unknown key", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "z": 1}]},
     "report[0]: z: unknown key; allowed: title, x, y, metric, ratio, claims"),
    ("report x not an axis", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "x": "sim.vehicle.mas"}]},
     "report[0]: x: 'sim.vehicle.mas' is not an axis of the spec (did you mean sim.vehicle.mass?); allowed: "
     "sim.vehicle.mass, sim.scenario.mu[0,2], design.lambda, design.i_w"),
    ("report y same as x", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "y": "sim.vehicle.mass"}]},
     "report[0]: y: 'sim.vehicle.mass': the same axis as x"),
    ("report bad metric", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "metric": "escape.escape_tme"}]},
     "report[0]: metric: 'escape.escape_tme' is not a metric column (did you mean escape.escape_time?)"),
    ("report ratio of a mode not run", {"scenarios": "s", "modes": ["1", "2B"], "grid": GRID,
                                        "report": [{**MAP, "ratio": "1/2A"}]},
     "report[0]: ratio: '1/2A': give two of the spec's modes as A/B (1, 2B)"),
    ("report bad threshold", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "claims": ["at least 2"]}]},
     "report[0]: claims[0]: 'at least 2': give a threshold \">= 1.8\""),
    ("report bare number", {"scenarios": "s", "grid": GRID, "report": [{**MAP, "claims": [{"threshold": 1.8}]}]},
     "report[0]: claims[0]: {'threshold': 1.8}: give a threshold"),
]  # fmt: skip


@pytest.mark.parametrize(("case", "doc", "message"), BAD_SPECS, ids=[c[0] for c in BAD_SPECS])
def test_a_bad_spec_is_one_line_naming_the_file_the_key_and_what_is_allowed(
    tmp_path: Path, case: str, doc: Any, message: str
) -> None:
    with pytest.raises(spec.SpecError) as err:
        expand(tmp_path, doc)
    text = str(err.value)
    assert "\n" not in text
    assert text.startswith(f"{tmp_path / 'spec.yaml'}: ")
    assert message in text


def test_unreadable_and_invalid_yaml_specs(tmp_path: Path) -> None:
    with pytest.raises(spec.SpecError, match=r"missing\.yaml: cannot read the sweep spec"):
        spec.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("grid: [1, 2\n")
    with pytest.raises(spec.SpecError, match=r"bad\.yaml:\d+: not valid YAML"):
        spec.load(bad)


def test_an_unknown_scenario_names_its_entry(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text("scenarios: [nowhere]\n")

    def resolve(name: str) -> Path:
        raise ParameterError(f"unknown scenario {name!r}")

    with pytest.raises(spec.SpecError, match=r"spec\.yaml: scenarios\[0\]: unknown scenario 'nowhere'"):
        spec.points(spec.load(path), resolve, lambda p, v: CATALOG, "v1")
