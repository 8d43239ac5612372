"""Yaw-rate reference (linear 2DOF model, lag, adhesion limit) and the PI's sign, limits and integral action."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_model.statics import rear_yaw_moment
from eaxle_params.schema import ParameterError
from eaxle_tv.vehicle import G, VehicleModel
from eaxle_tv.yawcontrol import ReferenceParams, TvState, YawController, YawControlParams

CAR = VehicleModel(
    mass=275.0,
    wheelbase=1.53,
    cg_to_front=0.8109,
    cg_height=0.28,
    track_rear=1.2,
    wheel_radius=0.22,
    cornering_stiffness_front=32000.0,
    cornering_stiffness_rear=46000.0,
    lift_area=3.0,
    air_density=1.2,
)
REF = ReferenceParams(time_constant=0.15, adhesion_margin=0.85, road_mu=1.6, road_grade=0.0, drive_time=0.5)
PI = YawControlParams(kp=2000.0, ki=10000.0, delta_tw_limit=400.0, delta_tw_rate=4000.0, min_speed=3.0)
DT = 1e-3


def bicycle_matrices(car: VehicleModel, v: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear single-track model, states (v_y, r), inputs δ_f and a yaw moment M_z (textbook form)."""
    m, a, b = car.mass, car.cg_to_front, car.cg_to_rear
    cf, cr = car.cornering_stiffness_front, car.cornering_stiffness_rear
    i_z = 120.0
    big_a = np.array(
        [
            [-(cf + cr) / (m * v), -v + (b * cr - a * cf) / (m * v)],
            [(b * cr - a * cf) / (i_z * v), -(a * a * cf + b * b * cr) / (i_z * v)],
        ]
    )
    b_delta = np.array([cf / m, a * cf / i_z])
    b_moment = np.array([0.0, 1.0 / i_z])
    return big_a, b_delta, b_moment


@given(st.floats(1.0, 40.0), st.floats(-0.2, 0.2))
def test_reference_is_the_bicycle_models_steady_state(v: float, steer: float) -> None:
    """r/δ = v/(L + K_us v²) with K_us = (m/L)(b/C_f − a/C_r): the steady state of the 2DOF model."""
    big_a, b_delta, _ = bicycle_matrices(CAR, v)
    steady = np.linalg.solve(big_a, -b_delta * steer)
    assert CAR.steady_yaw_rate(v, steer) == pytest.approx(float(steady[1]), rel=1e-9, abs=1e-12)


def test_neutral_steer_asks_beyond_adhesion() -> None:
    """5° at 80 km/h asks a neutral car for ≈1.27 rad/s (≈2.9 g), beyond μ = 1.6 with downforce."""
    a, b = CAR.cg_to_front, CAR.cg_to_rear
    neutral = dataclasses.replace(CAR, cornering_stiffness_rear=CAR.cornering_stiffness_front * a / b)
    assert neutral.understeer_gradient == pytest.approx(0.0, abs=1e-12)
    v, steer = 80.0 / 3.6, math.radians(5.0)
    r = neutral.steady_yaw_rate(v, steer)
    assert r == pytest.approx(1.27, abs=0.01)
    assert r * v / G == pytest.approx(2.9, abs=0.05)
    assert r * v > CAR.max_lateral_acceleration(1.6, v)
    controller = YawController(neutral, REF, PI)
    state = TvState()
    for _ in range(2000):
        state, out = controller.step(state, steer, v, 0.0, DT)
    assert out.yaw_rate_ref == pytest.approx(controller.yaw_rate_limit(v))
    assert out.yaw_rate_ref * v <= 0.85 * CAR.max_lateral_acceleration(1.6, v) * (1 + 1e-12)


@given(st.floats(0.5, 3.0), st.floats(0.0, 45.0), st.floats(-0.5, 0.5), st.floats(0.0, 40.0))
def test_adhesion_limit_is_the_cars_friction_circle(mu: float, v: float, grade: float, drive: float) -> None:
    """a_y,max² + a_d² = (μ g_n)², g_n = g·cos θ + aero/m: what the drive uses is not there laterally."""
    g_n = G * math.cos(grade) + CAR.lift_area * CAR.air_density * v * v / (2.0 * CAR.mass)
    assert CAR.normal_acceleration(v, grade) == pytest.approx(g_n, rel=1e-12)
    lateral = CAR.max_lateral_acceleration(mu, v, grade, drive)
    if drive >= mu * g_n:
        assert lateral == 0.0
    else:
        assert lateral**2 + drive**2 == pytest.approx((mu * g_n) ** 2, rel=1e-9)
    assert lateral <= CAR.max_lateral_acceleration(mu, v, 0.0, 0.0) * (1 + 1e-12)  # a grade and a drive only take


def test_reference_limit_follows_the_realized_drive_torque() -> None:
    """The cap uses T_Σ/(R_w m) of the allocation, low-passed with drive_time, and the road's cos θ."""
    ref = dataclasses.replace(REF, road_grade=0.34)
    controller = YawController(CAR, ref, PI)
    v, t_sum = 80.0 / 3.6, 420.0
    state = TvState()
    for _ in range(round(0.5 / DT)):  # one time constant: 1 − 1/e of the way
        state, _ = controller.step(state, 0.05, v, 0.0, DT, drive_torque=t_sum)
    a_d = t_sum / (CAR.wheel_radius * CAR.mass)
    assert state.drive == pytest.approx(a_d * (1.0 - math.exp(-1.0)), rel=1e-3)
    for _ in range(round(5.0 / DT)):
        state, out = controller.step(state, 0.5, v, 0.0, DT, drive_torque=t_sum)
    cap = 0.85 * CAR.max_lateral_acceleration(1.6, v, 0.34, a_d) / v
    assert out.yaw_rate_ref == pytest.approx(cap, rel=1e-4)
    assert cap < controller.yaw_rate_limit(v) * 0.95  # flat, no drive: ≥ 5 % more
    _, out = controller.step(state, 0.5, v, 0.0, DT, drive_torque=math.nan)  # unknown: keep the estimate
    assert out.yaw_rate_ref == pytest.approx(cap, rel=1e-4)


def test_oversteering_model_is_refused() -> None:
    with pytest.raises(ParameterError, match="oversteers"):
        dataclasses.replace(CAR, cornering_stiffness_rear=20000.0)


def test_reference_lag_is_first_order() -> None:
    """After one time constant of a steering step the reference is 1 − 1/e of its way."""
    controller = YawController(CAR, REF, PI)
    v, steer = 10.0, 0.02
    state = TvState()
    for _ in range(round(REF.time_constant / DT)):
        state, out = controller.step(state, steer, v, 0.0, DT)
    assert out.yaw_rate_ref_linear == pytest.approx((1.0 - math.exp(-1.0)) * CAR.steady_yaw_rate(v, steer), rel=1e-9)


steps = st.lists(st.tuples(st.floats(-0.3, 0.3), st.floats(0.0, 45.0), st.floats(-2.0, 2.0)), min_size=1, max_size=200)


@settings(max_examples=300)
@given(steps)
def test_reference_and_request_stay_within_their_limits(seq: list[tuple[float, float, float]]) -> None:
    """|r_ref| ≤ η μ (g + aero)/v_x, |ΔT_w*| ≤ its amplitude limit, |dΔT_w*/dt| ≤ its rate limit."""
    controller = YawController(CAR, REF, PI)
    state = TvState()
    for steer, v, r in seq:
        previous = state.delta_tw
        state, out = controller.step(state, steer, v, r, DT)
        assert abs(out.yaw_rate_ref) <= controller.yaw_rate_limit(v) * (1 + 1e-12)
        assert abs(out.delta_tw_request) <= PI.delta_tw_limit
        assert abs(out.delta_tw_request - previous) <= PI.delta_tw_rate * DT * (1 + 1e-9)


def test_too_little_left_yaw_asks_for_a_left_yaw_moment() -> None:
    """A positive yaw-rate error (turning left too slowly) gives ΔT_w* < 0, a positive yaw moment (eq. 55)."""
    controller = YawController(CAR, REF, PI)
    _, out = controller.step(TvState(), 0.05, 20.0, 0.0, DT)
    assert out.yaw_rate_error > 0.0
    assert out.delta_tw_request < 0.0
    assert rear_yaw_moment(out.delta_tw_request, CAR.track_rear, CAR.wheel_radius) > 0.0


def test_no_windup_behind_the_amplitude_limit() -> None:
    """After 10 s pinned at the limit, the request leaves it on the very step the error changes sign."""
    controller = YawController(CAR, REF, PI)
    state = TvState()
    for _ in range(10_000):
        state, out = controller.step(state, 0.05, 20.0, 0.0, DT)  # the car never yaws: error > 0
    assert out.delta_tw_request == -PI.delta_tw_limit
    r_over = out.yaw_rate_ref + 0.05
    state, out = controller.step(state, 0.05, 20.0, r_over, DT)
    assert out.delta_tw_request > -PI.delta_tw_limit


def test_no_windup_beyond_what_the_allocation_delivers() -> None:
    """Held 20 mrad/s short of the reference with only 120 N·m feasible (a 2A boundary): no windup.

    The integrator stops once the allocation falls short, so the request stays near the boundary
    instead of winding to the 400 N·m limit, and it comes back as soon as the error turns.
    """
    controller = YawController(CAR, REF, PI)
    state = TvState()
    feasible = -120.0
    realized = math.nan
    r_ref = 0.0
    requests = []
    for _ in range(5000):
        state, out = controller.step(state, 0.05, 20.0, r_ref - 0.02, DT, realized)
        r_ref = out.yaw_rate_ref
        realized = max(out.delta_tw_request, feasible)  # the allocator cannot go below −120 N·m
        requests.append(out.delta_tw_request)
    proportional = PI.kp * 0.02 * abs(CAR.delta_tw_per_yaw_moment)
    assert requests[-1] == pytest.approx(requests[-1000])  # it stopped winding
    assert feasible - proportional - 1.0 < requests[-1] < feasible  # beyond the feasible set by ≈ the P part
    for _ in range(20):  # the error turns: 20 ms later the request is back inside the feasible set
        state, out = controller.step(state, 0.05, 20.0, r_ref + 0.02, DT, realized)
        realized = max(out.delta_tw_request, feasible)
    assert out.delta_tw_request > feasible


def test_integral_action_removes_the_steady_error() -> None:
    """Closed loop on a more understeering car (C_f 30 % lower): the yaw-rate error goes to zero."""
    plant = dataclasses.replace(CAR, cornering_stiffness_front=0.7 * CAR.cornering_stiffness_front)
    v, steer = 15.0, 0.03
    big_a, b_delta, b_moment = bicycle_matrices(plant, v)
    controller = YawController(CAR, REF, PI)
    x = np.zeros(2)
    state = TvState()
    errors = []
    for _ in range(8000):
        state, out = controller.step(state, steer, v, float(x[1]), DT)
        moment = rear_yaw_moment(out.delta_tw_request, CAR.track_rear, CAR.wheel_radius)
        x = x + DT * (big_a @ x + b_delta * steer + b_moment * moment)
        errors.append(out.yaw_rate_error)
    passive = float(np.linalg.solve(big_a, -b_delta * steer)[1])
    assert abs(passive - out.yaw_rate_ref) > 0.02  # without TV the car misses the reference
    assert abs(errors[-1]) < 1e-4
    assert abs(out.delta_tw_request) < PI.delta_tw_limit


def test_rests_below_its_minimum_speed() -> None:
    controller = YawController(CAR, REF, PI)
    state = TvState(0.0, 50.0, -300.0)
    state, out = controller.step(state, 0.1, 1.0, 0.0, DT)
    assert state.integral == 0.0
    assert out.delta_tw_request == pytest.approx(-300.0 + PI.delta_tw_rate * DT)


def test_non_finite_input_holds_the_request() -> None:
    controller = YawController(CAR, REF, PI)
    state = TvState(0.1, 5.0, -42.0)
    new, out = controller.step(state, math.nan, 20.0, 0.0, DT)
    assert new == state and out.delta_tw_request == -42.0
