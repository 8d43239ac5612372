"""Safety properties of the mode logic over random input sequences (hypothesis).

Each example is a list of segments; a segment holds one input regime (speed, slips, requests,
faults, forced mode, missing messages) for a random number of steps. Every step is checked.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from hypothesis import event, given, settings
from hypothesis import strategies as st

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_supervisor.forcing import forced
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.signals import Inputs

from .support import DT, PARAMS, replaced, sample

SEQ = PARAMS.sequencing
FAULTS = PARAMS.faults
LAM = PARAMS.axle.ratios.lam
EPS = 1e-9


class Segment(NamedTuple):
    inp: Inputs
    steps: int
    silent: bool  # no message arrives during the segment: the input age grows
    temperature: float  # °C of both clutch packs


forced_targets = st.sampled_from(
    [
        None,
        None,
        None,
        forced(Mode.MODE_1, Clutch.NONE),
        forced(Mode.MODE_2A, Clutch.C1),
        forced(Mode.MODE_2A, Clutch.C2),
        forced(Mode.MODE_2B, Clutch.C1),
        forced(Mode.MODE_2B, Clutch.C2),
        forced(Mode.MODE_3, Clutch.NONE),
        forced(Mode.SAFE, Clutch.NONE),
    ]
)


@st.composite
def segments(draw: st.DrawFn) -> Segment:
    v = draw(st.one_of(st.sampled_from([0.0, 0.02, 0.2, 1.0, 5.5, 7.5, 8.5, 20.0]), st.floats(-1.0, 45.0)))
    inp = sample(
        v,
        slip_rl=draw(st.sampled_from([0.0, 0.05, 0.5, 1.5])),
        slip_rr=draw(st.sampled_from([0.0, 0.05, 0.5, 1.5, LAM - 1.0])),
        turn=draw(st.sampled_from([1.0, 1.1, 2.0])),
        torque_request=draw(st.sampled_from([0.0, 3.0, 100.0, 480.0])),
        park_request=draw(st.booleans()),
        delta_tw_request=draw(st.sampled_from([-300.0, -150.0, -50.0, 0.0, 50.0, 150.0, 300.0])),
        mode2a=draw(st.sampled_from([105.0, 350.0])),
        fx_rr=draw(st.sampled_from([0.0, 600.0])),
        diagnostic=draw(st.sampled_from([Fault.NONE] * 15 + [Fault.MOTOR, Fault.CAN_TIMEOUT, Fault.ACTUATOR])),
        forced=draw(forced_targets),
    )
    if draw(st.integers(0, 19)) == 0:
        inp = replaced(inp, **{draw(st.sampled_from(["v_x", "slip_c1", "torque_request", "temperature_c1"])): math.nan})
    temperature = draw(st.sampled_from([80.0, 80.0, 160.0, 175.0, 250.0]))
    return Segment(inp, draw(st.integers(1, 60)), draw(st.integers(0, 14)) == 0, temperature)


def faulty(inp: Inputs, time: float) -> bool:
    """A fault by the issue's definition, read off the inputs: NaN/inf, a reported fault, a timeout."""
    for name, value in zip(Inputs._fields, inp, strict=True):
        if isinstance(value, float) and name != "input_age" and not math.isfinite(value):
            return True
    if math.isinf(inp.input_age):
        return time > FAULTS.startup_grace
    return inp.diagnostic_fault != Fault.NONE or inp.input_age > FAULTS.input_timeout


def lock_speed_slip_ok(inp: Inputs, clutch: Clutch) -> bool:
    slip = inp.slip_c1 if clutch == Clutch.C1 else inp.slip_c2
    return abs(slip) <= SEQ.lock_slip_max + EPS or abs(inp.v_x) <= SEQ.lock_speed_max + EPS


@settings(max_examples=600, deadline=None)
@given(st.lists(segments(), min_size=1, max_size=25))
def test_safety_properties(plan: list[Segment]) -> None:
    sup = Supervisor(PARAMS)
    state = sup.initial()
    time = 0.0
    last_fault = -math.inf  # time of the last faulty input
    open_since: float | None = None  # time since a clutch was last engaged (None: never engaged)
    previous = None
    for seg in plan:
        age = 0.001
        for _ in range(seg.steps):
            time += DT
            age = age + DT if seg.silent else 0.001
            inp = seg.inp._replace(input_age=age, temperature_c1=seg.temperature, temperature_c2=seg.temperature)
            if math.isnan(seg.inp.temperature_c1):
                inp = inp._replace(temperature_c1=math.nan)
            state, out = sup.step(state, inp, DT)
            event(f"mode {out.mode.label}")
            # every output is a valid code
            assert out.mode in set(Mode) and out.active_clutch in set(Clutch)
            assert out.clutch_state in set(ClutchState) and out.fault in set(Fault)
            # dual lock never above standstill; 2B never above its speed limit
            if out.mode == Mode.MODE_3:
                assert abs(inp.v_x) <= SEQ.standstill_exit_speed
            if out.mode == Mode.MODE_2B:
                assert inp.v_x <= PARAMS.split_mu.speed_max
            # never two clutches engaged outside Mode 3; one clutch exactly in 2A and 2B
            assert (out.active_clutch == Clutch.BOTH) == (out.mode == Mode.MODE_3)
            if out.mode in (Mode.SAFE, Mode.MODE_1):
                assert out.active_clutch == Clutch.NONE and out.clutch_state == ClutchState.OPEN
            if out.mode in (Mode.MODE_2A, Mode.MODE_2B):
                assert out.active_clutch in (Clutch.C1, Clutch.C2)
            # no slipping clutch at or over its leave temperature (forced or not)
            if out.mode == Mode.MODE_2A:
                temperature = inp.temperature_c1 if out.active_clutch == Clutch.C1 else inp.temperature_c2
                assert temperature < PARAMS.thermal.temperature_limit - PARAMS.thermal.leave_margin
            # a fault reaches SAFE on the step its input shows it (bound: its detection time + one step)
            if faulty(inp, time):
                last_fault = time
                assert out.mode == Mode.SAFE and out.fault != Fault.NONE
            if previous is not None and previous.mode != out.mode:
                # recovery only with the fault gone for clear_time and a neutral request
                if previous.mode == Mode.SAFE:
                    assert time - last_fault >= FAULTS.clear_time - EPS
                    assert inp.torque_request <= FAULTS.neutral_torque
                # a clutch engages only from Mode 1, after both were open for release_time
                if out.active_clutch != Clutch.NONE:
                    assert previous.mode == Mode.MODE_1
                    assert open_since is None or open_since >= SEQ.release_time - EPS
                    event(f"{previous.mode.label} -> {out.mode.label}")
                # a lock engages only with a small slip or at a low speed
                if out.mode == Mode.MODE_2B:
                    assert lock_speed_slip_ok(inp, out.active_clutch)
            if out.active_clutch != Clutch.NONE:
                open_since = 0.0
            elif open_since is not None:
                open_since += DT
            previous = out
