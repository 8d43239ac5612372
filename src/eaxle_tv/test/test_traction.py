"""Traction control: the slip observer, the friction estimate and the wheel-torque bound."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from eaxle_params import paramfile
from eaxle_params.schema import build
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.step import AllocatorConfig
from eaxle_tv.traction import TractionControl, TractionOutput, TractionState
from eaxle_tv.vehicle import G

P = build(AllocatorConfig, *(lambda v: (v.values, v.sources))(paramfile.for_node("allocator", AllocatorNode.DEFAULTS)))
CAR, TC = P.vehicle, P.traction
R = CAR.wheel_radius
DT = 1e-3
LOAD = 0.5 * CAR.mass * G * CAR.cg_to_front / CAR.wheelbase  # N per rear wheel at rest, a_x = 0


def run(
    control: TractionControl,
    steps: int,
    v_x: float,
    omega: tuple[float, float],
    shaft: tuple[float, float] = (0.0, 0.0),
    wheel: tuple[float, float] = (0.0, 0.0),
    state: TractionState | None = None,
) -> tuple[TractionState, list[tuple[float, float]], tuple[float, float]]:
    """``steps`` steps at constant inputs: (state, bounds per step, last slips)."""
    s = TractionState() if state is None else state
    bounds = []
    out = None
    for _ in range(steps):
        s, out = control.step(s, v_x, 0.0, 0.0, omega, shaft, wheel, DT)
        bounds.append(out.limits)
    assert out is not None
    return s, bounds, (out.slip_left, out.slip_right)


@pytest.mark.parametrize("kappa", [0.0, 0.05, 0.3])
def test_the_observer_settles_on_the_kinematic_slip_ratio(kappa: float) -> None:
    """At speed the transient slip κ' converges to (ω R − V)/V (Pacejka 2012 §7.2), on each side."""
    v = 10.0
    free = TractionControl(CAR, dataclasses.replace(TC, enabled=True, kp=0.0, ki=0.0))
    _, _, slips = run(free, 2000, v, (v * (1.0 + kappa) / R, v / R))
    assert slips == pytest.approx((kappa, 0.0), abs=1e-6)


def test_at_standstill_the_slip_is_the_slip_distance_over_the_relaxation_length() -> None:
    free = TractionControl(CAR, dataclasses.replace(TC, kp=0.0, ki=0.0))
    _, _, slips = run(free, 100, 0.0, (0.1 / R, 0.0))  # 0.1 m/s for 0.1 s: 1 cm of deflection
    assert slips[0] == pytest.approx(0.01 / TC.relaxation_length, rel=1e-9)
    _, _, slips = run(free, 10_000, 0.0, (1.0 / R, 0.0))
    assert slips[0] == 1.0  # the patch slides: the deflection stops growing


def test_a_rolling_wheel_is_not_limited() -> None:
    """ω R = V: no slip, no bound, whatever torque the wheels carry."""
    _, bounds, _ = run(TractionControl(CAR, TC), 500, 10.0, (10.0 / R, 10.0 / R), (200.0, 200.0), (200.0, 200.0))
    assert all(b == (math.inf, math.inf) for b in bounds)


def test_a_spinning_wheel_gets_a_bound_below_its_torque() -> None:
    """The left wheel slips at 30 % (beyond any peak the estimate allows): its torque is cut, the right one is not."""
    v = 5.0
    carried = 1.5 * LOAD * R  # what a μ = 1.5 road carries: μ̂ = 1.5, κ_max = 1.3·0.0772·1.5 = 0.15
    _, bounds, slips = run(TractionControl(CAR, TC), 300, v, (1.3 * v / R, v / R), (carried, 0.0), (carried, 0.0))
    assert slips[0] == pytest.approx(0.3, abs=1e-3)
    left = [b[0] for b in bounds]
    assert math.isinf(left[0]) or left[0] <= carried
    assert all(0.0 <= b < carried for b in left[10:])
    assert all(b[1] == math.inf for b in bounds)


def test_the_slip_limit_follows_the_friction_the_wheel_uses() -> None:
    """The same 20 % slip is cut on a μ̂ = 1.2 road (peak at 0.09) and left alone on a μ̂ = 3 one (peak at 0.23)."""
    v = 5.0
    omega = (1.2 * v / R, v / R)
    for mu, cut in ((1.2, True), (3.0, False)):
        carried = mu * LOAD * R
        state, bounds, _ = run(TractionControl(CAR, TC), 300, v, omega, (carried, 0.0), (carried, 0.0))
        assert state.left.friction == pytest.approx(mu, rel=1e-6)  # steady: no wheel acceleration
        assert (bounds[-1][0] < carried) == cut


def test_the_limit_lifts_once_the_driver_asks_less_than_the_road_carries() -> None:
    v = 5.0
    control = TractionControl(CAR, TC)
    state, bounds, _ = run(control, 200, v, (1.3 * v / R, v / R), (300.0, 0.0), (300.0, 0.0))
    assert bounds[-1][0] < 300.0
    # the wheel grips again and the allocation gives it only 50 N·m: the bound rises past it and goes
    state, bounds, _ = run(control, 2000, v, (v / R, v / R), (50.0, 0.0), (50.0, 0.0), state)
    assert bounds[-1] == (math.inf, math.inf) and not state.left.limited


def test_a_binding_limit_is_not_lifted_by_its_own_rise() -> None:
    """The allocation gives the wheel exactly its bound: the limit holds while the slip falls back and the bound rises.

    Lifting compares the torque given with the bound it was given under, not with the new bound:
    the proportional term raises the bound by k_p·|s − s*| in one step as the wheel grips again.
    """
    v = 5.0
    control = TractionControl(CAR, TC)
    state, bounds, _ = run(control, 200, v, (1.3 * v / R, v / R), (300.0, 0.0), (300.0, 0.0))
    given = bounds[-1][0]
    assert given < 300.0
    rises = []
    for _ in range(300):  # the wheel grips again; each step the allocation gives it the last bound
        state, out = control.step(state, v, 0.0, 0.0, (v / R, v / R), (given, 0.0), (given, 0.0), DT)
        rises.append(out.limit_left - given)
        given = out.limit_left
        assert state.left.limited and math.isfinite(given)
    assert max(rises) > TC.release_margin  # the bound did rise faster than the margin in one step
    state, bounds, _ = run(control, 2, v, (v / R, v / R), (50.0, 0.0), (50.0, 0.0), state)
    assert bounds[-1] == (math.inf, math.inf) and not state.left.limited  # a request below it: lifted


def test_disabled_limits_nothing() -> None:
    off = TractionControl(CAR, dataclasses.replace(TC, enabled=False))
    _, bounds, _ = run(off, 100, 5.0, (2.0 * 5.0 / R, 5.0 / R), (300.0, 0.0), (300.0, 0.0))
    assert all(b == (math.inf, math.inf) for b in bounds)


finite = st.floats(-1e3, 1e3)


@given(st.lists(st.tuples(st.floats(-5.0, 40.0), finite, st.floats(-50.0, 400.0), finite, st.floats(0.0, 700.0)),
                min_size=1, max_size=60))  # fmt: skip
def test_bounds_are_never_negative_and_the_slip_stays_bounded(
    inputs: list[tuple[float, float, float, float, float]],
) -> None:
    """Whatever the speeds and torques: T_w,max ∈ [0, ∞], |κ'| ≤ 1, μ̂ ≥ 0."""
    control = TractionControl(CAR, TC)
    s = TractionState()
    for v_x, yaw, omega, shaft, wheel in inputs:
        s, out = control.step(s, v_x, 0.0, yaw * 1e-3, (omega, omega * 0.9), (shaft, -shaft), (wheel, wheel), DT)
        assert all(b >= 0.0 for b in out.limits)
        assert abs(out.slip_left) <= 1.0 and abs(out.slip_right) <= 1.0
        assert out.friction_left >= 0.0 and out.friction_right >= 0.0


def test_non_finite_inputs_hold_the_state() -> None:
    control = TractionControl(CAR, TC)
    state, _, _ = run(control, 100, 5.0, (1.3 * 5.0 / R, 5.0 / R), (300.0, 0.0), (300.0, 0.0))
    held, out = control.step(state, math.nan, 0.0, 0.0, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), DT)
    assert held == state and out.limit_left == state.left.integral
    held, out = control.step(state, 5.0, 0.0, 0.0, (math.inf, 5.0 / R), (0.0, 0.0), (0.0, 0.0), DT)
    assert held.left == state.left


@given(
    st.floats(0.0, 1500.0), st.floats(0.0, 1500.0), st.floats(-600.0, 600.0)
)
def test_drive_limit_is_the_largest_drive_torque_inside_both_wheel_bounds(
    limit_left: float, limit_right: float, delta_tw: float
) -> None:
    """At T_Σ = drive_limit(ΔT_w) both wheels keep their bounds and a little more breaks one: no ΔT_w is added."""
    out = TractionOutput(0.0, 0.0, 1.0, 1.0, limit_left, limit_right)
    s = out.drive_limit(delta_tw)
    assert s >= 0.0
    t_left, t_right = 0.5 * (s + delta_tw), 0.5 * (s - delta_tw)
    if s > 0.0:
        assert t_left <= limit_left + 1e-9 and t_right <= limit_right + 1e-9
        more = s + 1e-6
        assert 0.5 * (more + delta_tw) > limit_left or 0.5 * (more - delta_tw) > limit_right
    assert TractionOutput(0.0, 0.0, 1.0, 1.0, math.inf, math.inf).drive_limit(delta_tw) == math.inf
