"""The clutch packs' temperatures: read from a run, with the supervisor's limits, and drawn against them."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from eaxle_analysis.metrics import evaluate
from eaxle_analysis.plots import figure_clutch_temperatures, traces
from eaxle_analysis.results import RunResult
from eaxle_analysis.run import load_run
from eaxle_analysis.runinfo import ThermalLimits, thermal_limits
from eaxle_analysis.signals import AxleSignals, ClutchTemperatureSignals, wanted_fields
from eaxle_runtime.interface import AXLE_STATE

from .conftest import Runs
from .synthetic import pack_temperature
from .test_report import not_blank


def test_both_signal_sets_of_axle_state_are_read() -> None:
    fields = wanted_fields()[AXLE_STATE.name]
    assert set(AxleSignals.fields()) | set(ClutchTemperatureSignals.fields()) == set(fields)


def test_the_temperatures_and_limits_of_a_run(runs: Runs) -> None:
    run = load_run(runs.s2_mode2a)
    temp = ClutchTemperatureSignals.from_tables(run.bag.tables)
    expected = [pack_temperature(t) if t >= 0.3 else 80.0 for t in temp.t]
    assert np.allclose(temp.clutch_temperature_c1, expected)
    assert np.all(temp.clutch_temperature_c2 == 80.0)
    assert thermal_limits(run.info.parameters) == ThermalLimits(limit=180.0, leave=170.0, resume=140.0)
    assert thermal_limits({"sim": {"clutch_thermal.heat_capacity": 400.0}}) is None


def test_the_figure_is_drawn_and_skips_runs_without_temperatures(runs: Runs, tmp_path: Path) -> None:
    """A run recorded before the plant published the temperatures keeps its other signals and draws no figure."""
    run = load_run(runs.s2_mode2a)
    (trace,) = traces([RunResult(run.path, run.label, run, evaluate(run))])
    plot = figure_clutch_temperatures([trace], tmp_path / "t.png")
    assert plot is not None and not_blank(plot.path) and "no supervisor limit" not in plot.title
    axle = run.bag.tables[AXLE_STATE.name]
    kept = {k: v for k, v in axle.columns.items() if not k.startswith("clutch_temperature")}
    tables = {**run.bag.tables, AXLE_STATE.name: dataclasses.replace(axle, columns=kept)}
    old = dataclasses.replace(run, bag=dataclasses.replace(run.bag, tables=tables))
    assert AxleSignals.from_tables(old.bag.tables).clutch_energy_c1.size == axle.t.size
    assert figure_clutch_temperatures([dataclasses.replace(trace, run=old)], tmp_path / "old.png") is None
