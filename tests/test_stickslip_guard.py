"""The stick-slip guard in closed loop: it stops stick-slip near stick and costs nothing in Scenario II.

The guard (``eaxle_tv.stickguard``) bounds a Mode 2A clutch's torque so that its operating point
(F_N, Δω_c) stays outside the stick-slip region the linear model predicts, with a margin.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from mcap.reader import make_reader

from eaxle_analysis.bagread import read_bag
from eaxle_analysis.torsional import read_overlay
from eaxle_params import paramfile
from eaxle_params.schema import build
from eaxle_plant import simparams
from eaxle_runtime.interface import AXLE_STATE, MODE
from eaxle_supervisor.supervisor_node import SupervisorNode
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.step import AllocatorConfig
from eaxle_tv.stickguard import StickGuard

from .closedloop import Runs, metrics_of, record
from .test_paper_scenarios import SCENARIO_II

HAIRPIN = "hairpin_2a_near_stick"
OFF = {"allocator.stick_guard.enabled": False}
FIELDS = ["mode", "clutch_slip_speed_c1", "clutch_locked_c1", "shaft_torque_left"]
_VALUES = paramfile.for_node("allocator", AllocatorNode.DEFAULTS)
GUARD = StickGuard(*(lambda p: (p.axle, p.stick_guard))(build(AllocatorConfig, _VALUES.values, _VALUES.sources)))


def _axle(bag: Path) -> dict[str, np.ndarray]:
    table = read_bag(bag, {AXLE_STATE.name: FIELDS}).tables[AXLE_STATE.name]
    return {"t": np.asarray(table.t), **{f: np.asarray(table[f], dtype=np.float64) for f in FIELDS}}


def oscillation(t: np.ndarray, y: np.ndarray, start: float, end: float) -> float:
    """RMS of ``y`` about its 50 ms moving mean over [start, end] s: the torsional oscillation, N·m."""
    k = 50  # samples at 1 kHz
    w = (t >= start - 0.1) & (t <= end + 0.1)
    part = y[w]
    rest = (part - np.convolve(part, np.ones(k) / k, mode="same"))[k:-k]
    return float(np.sqrt(np.mean(rest**2)))


def stick_events(t: np.ndarray, locked: np.ndarray, start: float) -> int:
    """How often the slipping clutch stuck after ``start`` (its lock flag rising)."""
    flag = locked[t >= start] > 0.5
    return int(np.count_nonzero(flag[1:] & ~flag[:-1]))


def test_the_guard_stops_stick_slip_near_stick(tmp_path: Path) -> None:
    """Unguarded, the hairpin's forced 2A falls into stick-slip (a growing shaft-torque oscillation); guarded, not."""
    off_bag = record(tmp_path / "off", HAIRPIN, "2A", "C1", **OFF)
    on_bag = record(tmp_path / "on", HAIRPIN, "2A", "C1")
    off, on = _axle(off_bag), _axle(on_bag)
    # on the stick-slip map (the report's, eaxle modal's): unguarded 2A points inside the region, guarded none
    open_force = simparams.load()[1].driveline.clutch_open_force
    assert read_overlay(off_bag, 1, GUARD.boundary, open_force).inside > 100
    assert read_overlay(on_bag, 1, GUARD.boundary, open_force).count == 0  # the clutch was never closed
    # both run the same until the clutch is asked for torque near stick
    before_off = oscillation(off["t"], off["shaft_torque_left"], 3.0, 4.0)
    after_off = oscillation(off["t"], off["shaft_torque_left"], 6.0, 9.0)
    assert stick_events(off["t"], off["clutch_locked_c1"], 5.0) >= 20
    assert after_off > 10.0 * before_off and after_off > 5.0  # N·m: stick-slip, grown from the quiet turn-in
    assert stick_events(on["t"], on["clutch_locked_c1"], 0.0) == 0
    assert oscillation(on["t"], on["shaft_torque_left"], 6.0, 9.0) < 0.1 * after_off
    inside = (on["t"] >= 5.0) & (np.abs(on["clutch_slip_speed_c1"]) < GUARD.slip_ceiling)
    assert inside.any()  # the guarded run does slip inside the risk band: the guard is what holds it


def _messages(bag: Path) -> list[tuple[str, int, bytes]]:
    (path,) = bag.glob("*.mcap")
    with path.open("rb") as f:
        return [(c.topic, m.log_time, m.data) for _, c, m in make_reader(f).iter_messages()]


def test_the_guard_costs_nothing_in_scenario_ii(runs: Runs, tmp_path: Path) -> None:
    """Scenario II's 2A slips far above the guard's ceiling: every message and metric is the unguarded run's."""
    for scenario in SCENARIO_II:
        axle = _axle(runs.bag(scenario, "2A", "C1"))
        mode_2a = read_bag(runs.bag(scenario, "2A", "C1"), {AXLE_STATE.name: ["mode"]}).constants[MODE.typename]
        in_2a = axle["mode"] == mode_2a["MODE_2A"]
        assert in_2a.any() and np.abs(axle["clutch_slip_speed_c1"][in_2a]).min() > 5.0 * GUARD.slip_ceiling
    guarded = runs.bag(SCENARIO_II[0], "2A", "C1")
    unguarded = record(tmp_path / "off", SCENARIO_II[0], "2A", "C1", **OFF)
    assert _messages(guarded) == _messages(unguarded)
    assert metrics_of(guarded) == metrics_of(unguarded)


def test_the_supervisor_leaves_2a_before_the_risk_band() -> None:
    """The automatic supervisor's 2A exit slip lies above every slip the guard counts as at risk, at any F_N."""
    values = paramfile.for_node("supervisor", SupervisorNode.DEFAULTS).values
    slip_exit, slip_enter = float(values["tv.slip_exit"]), float(values["tv.slip_enter"])
    ceiling = GUARD.slip_ceiling / 1.1  # the band's upper edge itself (slip_ceiling carries 10 % on top)
    assert ceiling < slip_exit < slip_enter
    speeds = np.array(GUARD.boundary.speeds)
    forces = np.linspace(10.0, GUARD.clutch.normal_force_max, 300)
    margin = GUARD.params.margin
    edges = [b[1] for v in speeds for f in forces if (b := GUARD.boundary.slip_band(float(f), float(v), margin))]
    assert max(edges) < slip_exit
