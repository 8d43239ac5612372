"""The supervisor node in the embedded lockstep graph: rate, decisions, faults, SetMode, and with the allocator."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from eaxle_model.boundaries import delta_tw_max_mode2a, t0
from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_runtime.graph import Graph
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE, DIAGNOSTICS, DRIVER_INPUT, MODE, TV_STATUS, VEHICLE_STATE
from eaxle_runtime.messages import DiagnosticArray, DiagnosticStatus
from eaxle_supervisor.forcing import MODE_AUTO
from eaxle_supervisor.supervisor_node import SupervisorNode
from eaxle_tv.allocator_node import AllocatorNode

from .feeder import Feeder
from .support import PARAMS, RATIOS, motor_speed


def car(
    v_x: float = 10.0,
    slip_rl: float = 0.0,
    slip_rr: float = 0.0,
    t_sum: float = 100.0,
    steer: float = 0.0,
    tv: bool = True,
) -> dict[str, dict[str, Any]]:
    """Plant-like messages of a car at v_x (motor and clutch speeds from eqs. 2, 36, 47)."""
    w_l = motor_speed(v_x) * (1.0 + slip_rl)
    w_r = motor_speed(v_x) * (1.0 + slip_rr)
    d_l, o_l = unit_speeds(RATIOS, w_l)
    d_r, o_r = unit_speeds(RATIOS, w_r)
    out: dict[str, dict[str, Any]] = {
        AXLE_STATE.name: {
            "motor_speed_left": w_l,
            "motor_speed_right": w_r,
            "clutch_slip_speed_c1": d_l - o_r,
            "clutch_slip_speed_c2": d_r - o_l,
        },
        VEHICLE_STATE.name: {
            "vx": v_x,
            "slip_ratio_rl": slip_rl,
            "slip_ratio_rr": slip_rr,
            "normal_load_rl": 700.0,
            "normal_load_rr": 700.0,
        },
        DRIVER_INPUT.name: {"torque_request": t_sum, "steer_angle": steer},
    }
    if tv:
        out[TV_STATUS.name] = {"delta_tw_max_mode1": 100.0, "delta_tw_max_mode2a": 300.0}
    return out


@pytest.fixture
def graph() -> Iterator[Graph]:
    g = Graph()
    yield g
    g.close()


def wire(g: Graph) -> tuple[Feeder, list[Any]]:
    feeder = g.add(Feeder)
    g.add(SupervisorNode)
    return feeder, g.collect(MODE.name)


def diagnostics(g: Graph, level: int, name: str, message: str) -> None:
    g.publish(DIAGNOSTICS.name, DiagnosticArray(status=[DiagnosticStatus(level=level, name=name, message=message)]))


def test_split_mu_launch_at_100_hz_with_diagnostics(graph: Graph) -> None:
    feeder, modes = wire(graph)
    diag = graph.collect(DIAGNOSTICS.name, DiagnosticArray)
    feeder.script = lambda t: car(v_x=0.3, slip_rr=1.5, t_sum=480.0)
    graph.run(until=1.0)
    assert len(modes) == 100  # 1 s at the shipped rate_hz
    k = next(i for i, m in enumerate(modes) if m.mode == Mode.MODE_2B)
    assert (k + 1) * 0.01 == pytest.approx(PARAMS.split_mu.detect_time, abs=1e-9)
    assert modes[k].active_clutch == Clutch.C1 and modes[k].clutch_state == ClutchState.LOCK
    assert modes[k].reason == "split-mu: lock onto the gripping wheel" and not modes[k].forced
    own = [s for array in diag for s in array.status if s.name == "supervisor"]
    assert own[0].message.startswith("Mode 1" if k > 0 else "Mode 2B")  # detected at the first step or later
    assert any(s.message.startswith("Mode 2B") for s in own)


def test_input_timeout_reaches_safe_within_its_bound(graph: Graph) -> None:
    feeder, modes = wire(graph)
    feeder.script = lambda t: car() if t <= 0.3 else {}
    graph.run(until=0.5)
    k = next(i for i, m in enumerate(modes) if m.mode == Mode.SAFE)
    t_safe = (k + 1) * 0.01
    assert 0.3 + PARAMS.faults.input_timeout < t_safe <= 0.3 + PARAMS.faults.input_timeout + 0.01 + 1e-9
    assert modes[k].fault == Fault.COMMAND_TIMEOUT


def test_diagnostics_fault_and_recovery(graph: Graph) -> None:
    feeder, modes = wire(graph)
    feeder.script = lambda t: car(t_sum=0.0)
    graph.run(until=0.1)
    diagnostics(graph, 2, "eaxle_can/inverter/left", "inverter error 3")
    graph.run(until=0.11)
    assert modes[-1].mode == Mode.SAFE and modes[-1].fault == Fault.MOTOR
    graph.run(until=0.5)
    assert modes[-1].mode == Mode.SAFE  # the inverter still reports its error (and our own ERROR is ignored)
    diagnostics(graph, 0, "eaxle_can/inverter/left", "ok")
    graph.run(until=0.5 + PARAMS.faults.clear_time + 0.02)
    assert modes[-1].mode == Mode.MODE_1 and modes[-1].fault == Fault.NONE


def test_set_mode_forces_and_releases(graph: Graph) -> None:
    feeder, modes = wire(graph)
    feeder.script = lambda t: car(v_x=20.0)
    graph.run(until=0.05)
    answer = feeder.set_mode(int(Mode.MODE_2A), int(Clutch.C2))
    assert answer.accepted
    graph.run(until=0.1)
    assert (modes[-1].mode, modes[-1].active_clutch, modes[-1].forced) == (Mode.MODE_2A, Clutch.C2, True)
    refused = feeder.set_mode(int(Mode.MODE_2B), int(Clutch.NONE))
    assert not refused.accepted and "C1" in refused.reason
    assert feeder.set_mode(MODE_AUTO, 0).accepted
    graph.run(until=0.5)
    assert (modes[-1].mode, modes[-1].forced) == (Mode.MODE_1, False)  # nothing asks for 2A


def test_forced_mode_parameter() -> None:
    with Graph(overrides={"supervisor.forced_mode": "2B", "supervisor.forced_clutch": "C2"}) as g:
        feeder, modes = wire(g)
        feeder.script = lambda t: car(v_x=0.0, t_sum=480.0)
        g.run(until=0.05)
        assert (modes[0].mode, modes[0].active_clutch, modes[0].forced) == (Mode.MODE_2B, Clutch.C2, True)


def test_with_the_allocator_a_left_turn_deficit_engages_c1_slip(graph: Graph) -> None:
    """Closed through the allocator's TvStatus: steering left, the car not yawing, T_Σ* high -> 2A with C1."""
    feeder, modes = wire(graph)
    graph.add(AllocatorNode)
    cmds = graph.collect(AXLE_CMD.name)
    feeder.script = lambda t: car(v_x=20.0, t_sum=400.0, steer=0.05, tv=False)
    graph.run(until=1.0)
    assert modes[-1].mode == Mode.MODE_2A and modes[-1].active_clutch == Clutch.C1
    assert cmds[-1].mode == Mode.MODE_2A
    assert cmds[-1].clutch_torque_c1 > 0.0 and cmds[-1].clutch_normal_force_c1 > 0.0
    t_0 = t0(RATIOS, PARAMS.axle.motor.t_max)
    beyond_2a = float(delta_tw_max_mode2a(400.0, t_0, RATIOS, PARAMS.axle.clutch.capacity_slip))
    assert cmds[-1].delta_tw_request < -beyond_2a  # the need stays visible beyond the 2A boundary (eq. 30)
