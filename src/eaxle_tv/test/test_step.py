"""The allocator's control step without a host: the mode queue, timeout → SAFE, the safe ramp."""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Clutch, Mode
from eaxle_params import paramfile
from eaxle_params.schema import build
from eaxle_runtime.messages import AxleCommand, TvStatus
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.step import AT_REST, AllocatorConfig, CommandValues, ControlStep, Inputs, StatusValues

MS = 1_000_000
VALUES = paramfile.for_node("allocator", AllocatorNode.DEFAULTS)
P = build(AllocatorConfig, VALUES.values, VALUES.sources)
OMEGA_D, OMEGA_O = unit_speeds(P.axle.ratios, 500.0)  # split ring and output at 500 rad/s (eq. 2)
DRIVING: dict[str, Any] = {
           "steer": 0.0, "t_sum": 300.0, "v_x": 10.0, "yaw_rate": 0.0, "omega_m_left": 500.0, "omega_m_right": 500.0,
           "slip_c1": OMEGA_D - OMEGA_O, "slip_c2": OMEGA_D - OMEGA_O,
           "a_x": 0.0, "wheel_left": 10.0 / 0.225, "wheel_right": 10.0 / 0.225, "shaft_left": 150.0,
           "shaft_right": 150.0, "normal_force_c1": math.nan, "normal_force_c2": math.nan, "locked_c1": False,
           "locked_c2": False}  # fmt: skip


def step(core: ControlStep, now_ns: int, **changed: Any) -> CommandValues:
    """``core``'s step at ``now_ns`` with the DRIVING inputs (``changed`` replaced by name): its command, named."""
    return stepped(core, now_ns, **changed)[0]


def stepped(core: ControlStep, now_ns: int, **changed: Any) -> tuple[CommandValues, StatusValues]:
    """``core``'s step at ``now_ns`` with the DRIVING inputs (``changed`` replaced by name), both outputs named."""
    inputs: Inputs = tuple({**DRIVING, **changed}.values())
    command, status = core.step(now_ns, inputs)
    return CommandValues._make(command), StatusValues._make(status)


def test_a_mode_applies_from_the_first_step_after_its_stamp() -> None:
    core = ControlStep(P, start_ns=0)
    core.mode_received(2 * MS, Mode.MODE_2A, Clutch.C1)
    assert step(core, 1 * MS).mode == Mode.MODE_1  # the initial mode
    assert step(core, 2 * MS).mode == Mode.MODE_1  # stamped at this step: not yet in force
    assert step(core, 3 * MS).mode == Mode.MODE_2A


@given(st.lists(st.sampled_from([Mode.MODE_1, Mode.MODE_2A, Mode.MODE_2B]), min_size=1, max_size=8))
def test_modes_received_early_or_late_within_their_step_give_the_same_commands(modes: list[Mode]) -> None:
    """A ModeState delivered before or after a step's inputs (a ROS run) changes nothing: the stamp decides."""
    early, late = ControlStep(P, 0), ControlStep(P, 0)
    out_early, out_late = [], []
    for k, mode in enumerate(modes, start=1):
        early.mode_received(k * MS, mode, Clutch.C1)
        out_early.append(stepped(early, k * MS))
        out_late.append(stepped(late, k * MS))
        late.mode_received(k * MS, mode, Clutch.C1)
    assert out_early == out_late


def test_no_mode_within_the_timeout_is_safe() -> None:
    core = ControlStep(P, start_ns=0)
    timeout = round(P.mode_timeout * 1e9)
    assert step(core, timeout).mode == Mode.MODE_1
    assert step(core, timeout + MS).mode == Mode.SAFE
    core.mode_received(timeout + MS, Mode.MODE_1, Clutch.NONE)
    assert step(core, timeout + 2 * MS).mode == Mode.MODE_1  # a fresh ModeState restores it


def test_safe_opens_the_clutches_and_ramps_the_torque_to_zero() -> None:
    core = ControlStep(P, start_ns=0)
    core.mode_received(0, Mode.MODE_2A, Clutch.C1)
    steps = itertools.count(1)
    for _ in range(50):
        before = step(core, next(steps) * MS)
    core.mode_received(50 * MS, Mode.SAFE, Clutch.NONE)
    ramp = P.safe_torque_ramp * 1e-3  # N·m per 1 ms step
    previous = before.motor_torque_left
    while previous > 0.0:
        r = step(core, next(steps) * MS)
        assert r.mode == Mode.SAFE
        assert r.motor_torque_left == pytest.approx(max(previous - ramp, 0.0), abs=1e-9)
        assert (r.clutch_normal_force_c1, r.clutch_lock_c1, r.clutch_torque_c1) == (0.0, False, 0.0)
        previous = r.motor_torque_left
    assert r.motor_torque_right == 0.0


def test_only_a_given_clock_reaches_the_result() -> None:
    ticks = itertools.count()
    timed = ControlStep(P, 0, clock=lambda: float(next(ticks)))
    plain, again = ControlStep(P, 0), ControlStep(P, 0)
    command, status = stepped(timed, MS)
    assert status.solve_time == 1.0  # one tick of the given clock around the compiled step
    a, b = stepped(plain, MS), stepped(again, MS)
    assert a == b and a[1].solve_time == 0.0
    assert (command, status._replace(solve_time=0.0)) == a  # the clock changes nothing else


def test_mode_2b_allocates_with_the_plates_torque_until_the_clutch_locks() -> None:
    """Before the plates stick the 2B allocation takes eq. 46's torque at the measured F_N; once locked, the lock's."""
    engaging, locked = ControlStep(P, 0), ControlStep(P, 0)
    for core in (engaging, locked):
        core.mode_received(0, Mode.MODE_2B, Clutch.C1)
    a = step(engaging, MS, normal_force_c1=3000.0, locked_c1=False)
    b = step(locked, MS, normal_force_c1=3000.0, locked_c1=True)
    want = engaging.allocator.engaging_torque(3000.0, DRIVING["slip_c1"])
    assert want != 0.0 and a.clutch_torque_c1 == pytest.approx(want)
    r = P.axle.ratios
    assert b.clutch_torque_c1 == pytest.approx(-r.i_w * b.motor_torque_right / r.k2)  # the lock's c = −v/k_2 (eq. 34)


@pytest.mark.parametrize("inputs", [AT_REST[:-1], list(AT_REST), (*AT_REST, 0.0), (None, *AT_REST[1:])])
def test_inputs_that_are_not_the_step_s_tuple_are_refused(inputs: Any) -> None:
    """The compiled step's machine code is called without numba's type dispatch: what it cannot read raises."""
    with pytest.raises((TypeError, ValueError)):
        ControlStep(P, 0).step(MS, inputs)


def test_the_step_s_values_are_its_messages_fields_in_order() -> None:
    """The node builds AxleCommand and TvStatus from the step's two tuples as they are."""
    for values, message in ((CommandValues, AxleCommand), (StatusValues, TvStatus)):
        assert values._fields == tuple(f.name for f in dataclasses.fields(message))[1:]  # after the header
