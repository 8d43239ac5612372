"""Clutch heat in the closed loop: a long 2A run heats the pack to its limit, and the supervisor leaves 2A.

Scenario II at 80 km/h in automatic mode, with a pack of a tenth of the shipped heat capacity
(τ = 1.6 s instead of 16 s, so the 3 kW of slip reach the supervisor's leave temperature within
seconds instead of ≈ 18 s): 2A with C1 is left for Mode 1 at 170 °C with a WARN on /diagnostics,
refused until the pack has cooled below 140 °C, and the pack never reaches its 180 °C limit. With
the shipped packs Scenario II stays far below (its 7 s of 2A end at 122 °C; 2A would last ≈ 18.5 s).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_model.modes import Mode
from eaxle_runtime.interface import AXLE_STATE, DIAGNOSTICS, MODE
from eaxle_supervisor.params import ThermalParams
from eaxle_supervisor.supervisor_node import SupervisorConfig


def closed_loop(duration: float, **overrides: Any) -> tuple[list[Any], list[Any], list[Any], ThermalParams]:
    """(AxleState, ModeState, DiagnosticArray messages, the supervisor's thermal parameters) of one run."""
    cfg = RunConfig(scenario=scenarios.resolve("scenario2_80kmh_5deg"), mode="auto", duration=duration,
                    overrides=overrides)  # fmt: skip
    graph, _ = build(cfg)
    with graph:
        axle = graph.collect(AXLE_STATE.name, AXLE_STATE.type)
        modes = graph.collect(MODE.name, MODE.type)
        diagnostics = graph.collect(DIAGNOSTICS.name, DIAGNOSTICS.type)
        graph.run(until=duration + 1.0)
        thermal = graph.hosts["supervisor"].parameters(SupervisorConfig).thermal
    return axle, modes, diagnostics, thermal


def stamp(msg: Any) -> float:
    return float(msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)


def test_a_hot_pack_leaves_2a_before_its_limit() -> None:
    axle, modes, diagnostics, p = closed_loop(27.0, **{"sim.clutch_thermal.heat_capacity": 40.0})
    t = np.array([stamp(m) for m in axle])
    temperature = np.array([m.clutch_temperature_c1 for m in axle])
    mode_t = np.array([stamp(m) for m in modes])
    mode = np.array([int(m.mode) for m in modes])
    reasons = [m.reason for m in modes]
    leave, resume = p.temperature_limit - p.leave_margin, p.temperature_limit - p.resume_margin

    in_2a = mode == Mode.MODE_2A
    assert in_2a.any()
    exits = [k for k in range(1, len(mode)) if in_2a[k - 1] and not in_2a[k]]
    entries = [k for k in range(1, len(mode)) if in_2a[k] and not in_2a[k - 1]]
    assert exits, "2A was never left"
    for k in exits:
        assert reasons[k] == "clutch temperature limit"
        at_exit = temperature[np.searchsorted(t, mode_t[k]) - 1]  # the AxleState the decision read
        assert leave <= at_exit < leave + 1.0
    for k in entries[1:]:  # every re-entry after a cool-down
        assert temperature[np.searchsorted(t, mode_t[k]) - 1] <= resume
    assert len(entries) >= 2  # it cooled and came back
    assert temperature.max() < p.temperature_limit  # the release keeps the pack below its limit
    assert temperature.max() > leave
    statuses = [s for d in diagnostics for s in d.status if s.name == "supervisor"]
    warnings = [s.message for s in statuses if "clutch hot" in s.message]
    assert warnings and "C1" in warnings[0]


def test_the_shipped_packs_stay_cool_in_scenario_2() -> None:
    axle, modes, _, p = closed_loop(28.0)
    temperature = np.array([m.clutch_temperature_c1 for m in axle])
    assert {int(m.mode) for m in modes} >= {Mode.MODE_2A}
    assert "clutch temperature limit" not in {m.reason for m in modes}
    assert 110.0 < temperature.max() < p.temperature_limit - p.resume_margin  # heated, far from the limit
