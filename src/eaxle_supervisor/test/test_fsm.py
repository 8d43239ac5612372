"""The mode logic scenario by scenario: split-μ → 2B, TV saturation → 2A, park → 3, faults → SAFE, forcing."""

from __future__ import annotations

import math

import pytest

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_supervisor.forcing import forced
from eaxle_supervisor.fsm import Supervisor
from eaxle_supervisor.signals import Inputs, Outputs

from .support import DT, PARAMS, hold, replaced, run, sample

SPLIT = PARAMS.split_mu
TV = PARAMS.tv
SEQ = PARAMS.sequencing


def modes(outs: list[Outputs]) -> list[Mode]:
    return [o.mode for o in outs]


def first(outs: list[Outputs], mode: Mode) -> int:
    return modes(outs).index(mode)


# ---- split-μ → 2B ----------------------------------------------------------------------------------


@pytest.mark.parametrize(("slip_rl", "slip_rr", "clutch"), [(0.0, 1.5, Clutch.C1), (1.5, 0.0, Clutch.C2)])
def test_split_mu_launch_locks_onto_the_gripping_wheel(slip_rl: float, slip_rr: float, clutch: Clutch) -> None:
    """Right wheel spinning, left gripping, full request from rest: C1 locks after the detection time (C2 mirrored)."""
    launch = sample(0.3, torque_request=480.0, slip_rl=slip_rl, slip_rr=slip_rr)
    _, outs = run(hold(launch, 0.2))
    k = first(outs, Mode.MODE_2B)
    assert k * DT == pytest.approx(SPLIT.detect_time - DT, abs=1e-9)  # the detect_time-th sample fires
    assert outs[k].active_clutch == clutch and outs[k].clutch_state == ClutchState.LOCK
    assert all(o.mode == Mode.MODE_1 for o in outs[:k])


def test_short_split_mu_is_ignored() -> None:
    """Spins one sample shorter than the detection time, twice, do not lock."""
    spin = sample(0.3, torque_request=480.0, slip_rr=1.5)
    still = sample(0.3, torque_request=480.0)
    short = round(SPLIT.detect_time / DT) - 1
    _, outs = run([spin] * short + [still] + [spin] * short + [still] * 10)
    assert set(modes(outs)) == {Mode.MODE_1}


def test_both_wheels_spinning_is_no_split() -> None:
    _, outs = run(hold(sample(0.3, torque_request=480.0, slip_rl=1.4, slip_rr=1.5), 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_no_lock_at_speed_with_a_large_slip() -> None:
    """Between lock_speed_max and the 2B limit the clutch slip must be small for the lock."""
    v = 0.5 * (SEQ.lock_speed_max + SPLIT.speed_max - SPLIT.speed_hysteresis)
    inp = sample(v, torque_request=480.0, slip_rr=1.5)
    assert abs(inp.slip_c1) > SEQ.lock_slip_max
    _, outs = run(hold(inp, 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_2b_is_left_above_its_speed_limit_at_once() -> None:
    state, _ = run(hold(sample(0.3, torque_request=480.0, slip_rr=1.5), 0.2))
    assert state.mode == Mode.MODE_2B
    too_fast = sample(SPLIT.speed_max + 0.01, torque_request=480.0, slip_rr=1.5)
    state, outs = run([too_fast], state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "above the 2B speed limit"


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_2b_is_entered_only_below_its_speed_hysteresis(direction: float) -> None:
    """Right wheel at λ times the left (C1 synchronous, Δω_c1 = 0): only |v_x| decides, forward or reversing."""
    lam = PARAMS.axle.ratios.lam
    below, inside = (
        sample(direction * (SPLIT.speed_max - k * SPLIT.speed_hysteresis), torque_request=480.0, slip_rr=lam - 1.0)
        for k in (1.5, 0.5)
    )
    assert below.slip_c1 == pytest.approx(0.0, abs=1e-9) and inside.slip_c1 == pytest.approx(0.0, abs=1e-9)
    _, outs = run(hold(below, 0.5))
    assert Mode.MODE_2B in modes(outs)
    _, outs = run(hold(inside, 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_2b_ends_when_the_overdriven_wheel_grips() -> None:
    state, _ = run(hold(sample(0.3, torque_request=480.0, slip_rr=1.5), 0.2))
    grip = sample(1.0, torque_request=480.0, slip_rr=0.7, fx_rr=SPLIT.end_mu * 700.0 * 1.1)
    _, outs = run(hold(grip, 1.0), state)
    k = first(outs, Mode.MODE_1)
    assert outs[k].reason == "split-mu ended"
    assert k * DT >= SPLIT.end_time - DT - 1e-9
    assert outs[k - 1].time_in_mode >= SEQ.dwell_min - DT - 1e-9


def test_2b_ends_when_the_driver_lifts_after_the_dwell() -> None:
    state, _ = run(hold(sample(0.3, torque_request=480.0, slip_rr=1.5), 0.2))
    lift = sample(1.0, torque_request=0.0, slip_rr=0.5)
    _, outs = run(hold(lift, 1.0), state)
    k = first(outs, Mode.MODE_1)
    assert outs[k].reason == "traction request released"
    assert outs[k].time_in_mode == 0.0
    assert outs[k - 1].time_in_mode >= SEQ.dwell_min - DT - 1e-9


# ---- reversing: every speed limit applies to |v_x| ---------------------------------------------------


def test_forced_2b_does_not_lock_reversing_beyond_its_speed_limit() -> None:
    """Forced 2B with C2 at v_x = −8.5 m/s (|v_x| above the 8 m/s limit), Δω_c2 = 13.65 rad/s, inputs 1 ms old."""
    inp = sample(-8.5, forced=forced(Mode.MODE_2B, Clutch.C2), slip_c2=13.65)
    assert abs(inp.slip_c2) <= SEQ.lock_slip_max  # only the speed forbids the lock
    _, outs = run([inp])
    assert outs[0].mode == Mode.MODE_1 and outs[0].active_clutch == Clutch.NONE
    assert outs[0].clutch_state == ClutchState.OPEN


def test_2b_is_left_reversing_above_its_speed_limit() -> None:
    """A forced 2B engaged reversing slowly is left on the first step |v_x| exceeds the limit (also forced)."""
    lock = forced(Mode.MODE_2B, Clutch.C2)
    state, outs = run([sample(-1.0, forced=lock)])
    assert outs[0].mode == Mode.MODE_2B
    speeds = [-1.0 - 0.25 * k for k in range(1, 233)]  # to −59 m/s
    _, outs = run([sample(v, forced=lock) for v in speeds], state)
    k = first(outs, Mode.MODE_1)
    assert abs(speeds[k]) > SPLIT.speed_max >= abs(speeds[k - 1])
    assert outs[k].reason == "above the 2B speed limit"
    assert Mode.MODE_2B not in modes(outs[k:])


def test_2a_speed_floor_is_on_the_magnitude() -> None:
    """Reversing fast with a clutch slip that helps (ω_wR/ω_wL > λ reversed) is above 2A's speed floor."""
    lam = PARAMS.axle.ratios.lam
    fast = sample(-20.0, delta_tw_request=-150.0, turn=1.2 * lam)
    _, outs = run(hold(fast, 0.5))
    assert Mode.MODE_2A in modes(outs) and outs[-1].active_clutch == Clutch.C1
    slow = sample(-(TV.speed_min - 0.1), delta_tw_request=-150.0, turn=1.2 * lam)
    _, outs = run(hold(slow, 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


# ---- TV saturation → 2A ----------------------------------------------------------------------------


@pytest.mark.parametrize(("delta_tw", "clutch"), [(-150.0, Clutch.C1), (150.0, Clutch.C2)])
def test_tv_saturation_slips_the_helping_clutch(delta_tw: float, clutch: Clutch) -> None:
    """|ΔT_w*| beyond the Mode 1 boundary: C1 for a left turn (ΔT_w* < 0), C2 for a right turn."""
    _, outs = run(hold(sample(20.0, delta_tw_request=delta_tw, mode1=100.0, mode2a=350.0), 0.5))
    k = first(outs, Mode.MODE_2A)
    assert k * DT == pytest.approx(TV.detect_time - DT, abs=1e-9)
    assert outs[k].active_clutch == clutch and outs[k].clutch_state == ClutchState.SLIP


def test_no_2a_when_the_clutch_slips_the_wrong_way() -> None:
    """A right wheel turning λ times faster than the left reverses C1's slip: it cannot help a left turn."""
    inp = sample(20.0, delta_tw_request=-150.0, turn=1.2 * PARAMS.axle.ratios.lam)
    assert inp.slip_c1 > 0.0  # Δω_c1 = ω_dL − ω_oR > 0: |ω_oR| > |ω_dL|
    _, outs = run(hold(inp, 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_no_2a_below_its_speed_or_when_2a_cannot_do_better() -> None:
    _, slow = run(hold(sample(TV.speed_min - 0.1, delta_tw_request=-150.0), 0.5))
    _, flat = run(hold(sample(20.0, delta_tw_request=-150.0, mode1=100.0, mode2a=100.0 + 0.5 * TV.margin_on), 0.5))
    assert set(modes(slow)) == set(modes(flat)) == {Mode.MODE_1}


def test_2a_hysteresis_and_exit_when_the_request_fits() -> None:
    state, _ = run(hold(sample(20.0, delta_tw_request=-150.0), 0.2))
    assert state.mode == Mode.MODE_2A
    inside = sample(20.0, delta_tw_request=-(100.0 - 0.5 * TV.margin_off))  # in the band: stay
    state, outs = run(hold(inside, 1.0), state)
    assert set(modes(outs)) == {Mode.MODE_2A}
    fits = sample(20.0, delta_tw_request=-(100.0 - 1.5 * TV.margin_off))
    _, outs = run([fits], state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "TV request fits Mode 1"


def test_2a_leaves_near_stick_at_once() -> None:
    state, _ = run(hold(sample(20.0, delta_tw_request=-150.0), 0.2))
    near = sample(20.0, delta_tw_request=-150.0)._replace(slip_c1=-0.5 * TV.slip_exit)
    _, outs = run([near], state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "clutch slip near stick"


@pytest.mark.parametrize("forced_2a", [False, True])
def test_2a_temperature_limit_and_cool_down(forced_2a: bool) -> None:
    """A pack at limit − leave margin ends 2A (forced too); 2A comes back only below limit − resume margin."""
    p = PARAMS.thermal
    turn = sample(20.0, delta_tw_request=-150.0)
    if forced_2a:
        turn = turn._replace(forced=forced(Mode.MODE_2A, Clutch.C1))
    state, outs = run(hold(turn, 0.2))
    assert outs[-1].mode == Mode.MODE_2A
    warm = turn._replace(temperature_c1=p.temperature_limit - p.leave_margin - 0.01)
    state, outs = run([warm], state)
    assert outs[0].mode == Mode.MODE_2A  # not yet
    hot = turn._replace(temperature_c1=p.temperature_limit - p.leave_margin)
    state, outs = run([hot], state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "clutch temperature limit"
    cooling = turn._replace(temperature_c1=p.temperature_limit - p.resume_margin + 0.01)
    state, outs = run(hold(cooling, 1.0), state)
    assert set(modes(outs)) == {Mode.MODE_1}
    state, outs = run(hold(turn._replace(temperature_c1=p.temperature_limit - p.resume_margin), 0.5), state)
    assert Mode.MODE_2A in modes(outs)


# ---- Mode 3 ----------------------------------------------------------------------------------------


def test_park_at_standstill_and_release() -> None:
    state, outs = run([sample(0.0, park_request=True, torque_request=0.0)])
    assert outs[0].mode == Mode.MODE_3 and outs[0].active_clutch == Clutch.BOTH
    state, outs = run([sample(0.0, torque_request=0.0)], state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "park released"


def test_no_park_hold_while_moving() -> None:
    _, outs = run(hold(sample(SEQ.standstill_speed * 2, park_request=True, torque_request=0.0), 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_park_hold_is_left_when_the_car_rolls() -> None:
    state, _ = run([sample(0.0, park_request=True, torque_request=0.0)])
    _, outs = run([sample(SEQ.standstill_exit_speed + 0.01, park_request=True, torque_request=0.0)], state)
    assert outs[0].mode == Mode.MODE_1


# ---- faults ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("bad", "fault"),
    [
        ({"v_x": math.nan}, Fault.IMPLAUSIBLE_INPUT),
        ({"torque_request": math.inf}, Fault.IMPLAUSIBLE_INPUT),
        ({"torque_request": -10.0}, Fault.IMPLAUSIBLE_INPUT),
        ({"diagnostic_fault": Fault.MOTOR}, Fault.MOTOR),
        ({"input_age": 1.01 * PARAMS.faults.input_timeout}, Fault.COMMAND_TIMEOUT),
        ({"input_age": math.nan}, Fault.COMMAND_TIMEOUT),
        ({"input_age": -0.001}, Fault.COMMAND_TIMEOUT),
        ({"input_age": -math.inf}, Fault.COMMAND_TIMEOUT),
    ],
)
def test_a_fault_is_safe_on_the_step_it_is_seen(bad: dict[str, object], fault: Fault) -> None:
    state, _ = run(hold(sample(20.0, delta_tw_request=-150.0), 0.2))
    assert state.mode == Mode.MODE_2A
    _, outs = run([replaced(sample(20.0, delta_tw_request=-150.0), **bad)], state)
    assert outs[0].mode == Mode.SAFE and outs[0].fault == fault
    assert outs[0].active_clutch == Clutch.NONE and outs[0].clutch_state == ClutchState.OPEN


NUMBERS = [f for f, v in zip(Inputs._fields, sample(), strict=True) if type(v) is float and f != "input_age"]


@pytest.mark.parametrize("field", NUMBERS)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_a_non_finite_input_is_safe_on_the_step_it_is_seen(field: str, value: float) -> None:
    """NaN or ±inf in any number the mode logic reads is FAULT_IMPLAUSIBLE_INPUT (in the input age: a timeout)."""
    lock = forced(Mode.MODE_2B, Clutch.C1)
    state, outs = run([sample(1.0, forced=lock)])
    assert outs[0].mode == Mode.MODE_2B
    _, outs = run([replaced(sample(1.0, forced=lock), **{field: value})], state)
    assert outs[0].mode == Mode.SAFE and outs[0].fault == Fault.IMPLAUSIBLE_INPUT


@pytest.mark.parametrize("dt", [math.nan, math.inf, -math.inf, -DT])
def test_a_bad_step_time_is_safe_and_leaves_the_state_finite(dt: float) -> None:
    """dt NaN, infinite or negative is FAULT_IMPLAUSIBLE_INPUT; it does not advance (or poison) any timer."""
    sup = Supervisor(PARAMS)
    lock = sample(1.0, forced=forced(Mode.MODE_2B, Clutch.C1))
    state, outs = run([lock], sup=sup)
    assert outs[0].mode == Mode.MODE_2B
    bad, out = sup.step(state, lock, dt)
    assert out.mode == Mode.SAFE and out.fault == Fault.IMPLAUSIBLE_INPUT and out.time_in_mode == 0.0
    timers = ("time", "time_in_mode", "since_release", "split_time", "split_end_time", "tv_time", "clear_time")
    assert [getattr(bad, t) for t in timers] == [state.time, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # the lock released
    # recovery as after any fault: clear_time of good steps with a neutral request
    _, outs = run(hold(sample(1.0, torque_request=0.0), 2.0 * PARAMS.faults.clear_time), bad, sup)
    k = first(outs, Mode.MODE_1)
    assert k * DT == pytest.approx(PARAMS.faults.clear_time - DT, abs=1e-9)


def test_recovery_needs_the_fault_gone_and_a_neutral_request() -> None:
    p = PARAMS.faults
    state, outs = run([sample(20.0, diagnostic=Fault.ACTUATOR)])
    assert outs[0].mode == Mode.SAFE
    state, outs = run(hold(sample(20.0, torque_request=100.0), 2.0), state)  # cleared, pedal pressed
    assert set(modes(outs)) == {Mode.SAFE} and outs[-1].fault == Fault.ACTUATOR
    state, outs = run([sample(20.0, torque_request=0.0, diagnostic=Fault.ACTUATOR)], state)
    state, outs = run(hold(sample(20.0, torque_request=0.0), 2.0), state)
    k = first(outs, Mode.MODE_1)
    assert k * DT == pytest.approx(p.clear_time - DT, abs=1e-9)
    assert outs[k].fault == Fault.NONE


def test_startup_grace_then_timeout() -> None:
    never = sample(0.0, age=math.inf, torque_request=0.0)
    _, outs = run(hold(never, 2.0 * PARAMS.faults.startup_grace))
    k = first(outs, Mode.SAFE)
    assert k * DT == pytest.approx(PARAMS.faults.startup_grace, abs=DT + 1e-9)
    assert outs[k].fault == Fault.COMMAND_TIMEOUT


# ---- forced modes ------------------------------------------------------------------------------------


def test_forced_modes_bypass_detection_but_release_before_engaging() -> None:
    """Forced 2A with C1, then 2B with C2: C1 opens, both stay open for release_time, then C2 locks."""
    slip_c1 = forced(Mode.MODE_2A, Clutch.C1)
    lock_c2 = forced(Mode.MODE_2B, Clutch.C2)
    state, outs = run([sample(1.0, forced=slip_c1)])
    assert outs[0].mode == Mode.MODE_2A and outs[0].active_clutch == Clutch.C1 and outs[0].forced
    _, outs = run(hold(sample(1.0, forced=lock_c2), 0.5), state)
    assert outs[0].mode == Mode.MODE_1 and outs[0].reason == "forced change: release first"
    k = first(outs, Mode.MODE_2B)
    assert outs[k].active_clutch == Clutch.C2
    assert k * DT >= SEQ.release_time - 1e-9


def test_forced_2b_still_respects_its_speed_limit_and_forced_3_standstill() -> None:
    lock = forced(Mode.MODE_2B, Clutch.C1)
    _, outs = run(hold(sample(SPLIT.speed_max + 1.0, forced=lock), 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}
    _, outs = run(hold(sample(5.0, forced=forced(Mode.MODE_3, Clutch.NONE)), 0.5))
    assert set(modes(outs)) == {Mode.MODE_1}


def test_forced_mode_1_never_couples_and_auto_releases() -> None:
    hold_1 = forced(Mode.MODE_1, Clutch.NONE)
    state, outs = run(hold(sample(20.0, delta_tw_request=-150.0, forced=hold_1), 1.0))
    assert set(modes(outs)) == {Mode.MODE_1} and all(o.forced for o in outs)
    _, outs = run(hold(sample(20.0, delta_tw_request=-150.0), 0.5), state)
    assert Mode.MODE_2A in modes(outs) and not outs[-1].forced


def test_forced_safe_and_back() -> None:
    state, outs = run([sample(20.0, forced=forced(Mode.SAFE, Clutch.NONE))])
    assert outs[0].mode == Mode.SAFE and outs[0].fault == Fault.NONE
    _, outs = run(hold(sample(20.0, torque_request=0.0), 1.0), state)
    assert outs[-1].mode == Mode.MODE_1
