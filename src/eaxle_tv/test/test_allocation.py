"""The allocator equals the lexicographic linear program and lands on the paper's boundaries."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from eaxle_model.axle import AxleParams
from eaxle_model.boundaries import (
    clutch_torque_on_mode2a_boundary,
    delta_tw_max_mode1,
    delta_tw_max_mode2a,
    mode2a_knee,
    wheel_torque_max_mode2b,
)
from eaxle_model.friction import slip_torque_of
from eaxle_model.gears import ToothSet
from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Clutch, Mode
from eaxle_model.statics import transfer_sign, wheel_torques
from eaxle_tv.allocation import Allocation, Allocator, AllocatorParams

from . import lpref
from .strategies import SHIPPED, axles

PARAMS = AllocatorParams(slip_speed_min=0.5)
NO_LIMIT = (math.inf, math.inf)
#: Traction limits on a wheel's torque: none, a wheel that may not drive, or anything up to above 2B's (1 + λ)·T_0.
wheel_limits = st.one_of(st.just(math.inf), st.just(0.0), st.floats(0.0, 1500.0))
TABLE_3 = Allocator(SHIPPED, PARAMS)
T_0 = SHIPPED.t0
speeds = st.floats(0.0, 1.05 * SHIPPED.motor.speed_max)
modes = st.sampled_from([Mode.MODE_1, Mode.MODE_2A, Mode.MODE_2B])
clutches = st.sampled_from([Clutch.C1, Clutch.C2])
#: (axle, mode, clutch, ω_mL, ω_mR, T_Σ*, ΔT_w*, traction limits): mostly infeasible requests.
REQUESTS = (
    axles(),
    modes,
    clutches,
    speeds,
    speeds,
    st.floats(-50.0, 2000.0),
    st.floats(-2000.0, 2000.0),
    st.tuples(wheel_limits, wheel_limits),
)
#: A lock capacity below the LP solver's feasibility tolerance (1e-7), on a λ ≈ 1.07 axle.
TINY_LOCK = dataclasses.replace(
    SHIPPED,
    teeth=ToothSet(18, 24, 22, 14, 12, 12, 20),
    clutch=dataclasses.replace(SHIPPED.clutch, capacity_slip=0.0, capacity_lock=5.96e-08),
)


def slip_speeds(axle: AxleParams, omega_m_left: float, omega_m_right: float) -> tuple[float, float, float, float]:
    """Δω_c1, Δω_c2 (eq. 47) and the magnitude slips |ω_dL| − |ω_oR|, |ω_dR| − |ω_oL| (unit kinematics, eq. 2)."""
    r = axle.ratios
    d_left, o_left = unit_speeds(r, omega_m_left)
    d_right, o_right = unit_speeds(r, omega_m_right)
    return d_left - o_right, d_right - o_left, abs(d_left) - abs(o_right), abs(d_right) - abs(o_left)


def slip_bounds(axle: AxleParams, slip: float, magnitude_slip: float) -> tuple[float, float]:
    """T_c of a slipping clutch opposes the slip (T_c·(|ω_d| − |ω_o|) ≥ 0) and is capped by eq. 46 at F_N,max."""
    if abs(slip) < PARAMS.slip_speed_min or magnitude_slip == 0.0:
        return (0.0, 0.0)
    cap = abs(slip_torque_of(axle.clutch, axle.clutch.normal_force_max, slip))
    return (0.0, cap) if magnitude_slip > 0.0 else (-cap, 0.0)


def reference(
    axle: AxleParams,
    mode: Mode,
    clutch: Clutch,
    w_l: float,
    w_r: float,
    t_sum: float,
    delta_tw: float,
    traction: tuple[float, float] = NO_LIMIT,
) -> tuple[float, float, float, float]:
    allocator = Allocator(axle, PARAMS)
    limits = allocator.motor_limits(w_l, w_r)
    slip1, slip2, mag1, mag2 = slip_speeds(axle, w_l, w_r)
    none = (0.0, 0.0)
    if mode == Mode.MODE_1:
        x = lpref.lexicographic(axle.ratios, limits, none, none, t_sum, delta_tw, wheel_max=traction)
    elif mode == Mode.MODE_2A:
        c1 = slip_bounds(axle, slip1, mag1) if clutch == Clutch.C1 else none
        c2 = slip_bounds(axle, slip2, mag2) if clutch == Clutch.C2 else none
        x = lpref.lexicographic(axle.ratios, limits, c1, c2, t_sum, delta_tw, wheel_max=traction)
    else:
        lock = (-axle.clutch.capacity_lock, axle.clutch.capacity_lock)
        c1, c2 = (lock, none) if clutch == Clutch.C1 else (none, lock)
        low = "right" if clutch == Clutch.C1 else "left"  # the wheel the lock overdrives
        grip = (traction[0], math.inf) if clutch == Clutch.C1 else (math.inf, traction[1])  # only the gripping wheel's
        x = lpref.lexicographic(axle.ratios, limits, c1, c2, t_sum, delta_tw, zero_wheel=low, wheel_max=grip)
    return float(x[0]), float(x[1]), float(x[2]), float(x[3])


def allocate(
    axle: AxleParams,
    mode: Mode,
    clutch: Clutch,
    w_l: float,
    w_r: float,
    t_sum: float,
    delta_tw: float,
    traction: tuple[float, float] = NO_LIMIT,
) -> Allocation:
    slip1, slip2, _, _ = slip_speeds(axle, w_l, w_r)
    return Allocator(axle, PARAMS).allocate(
        t_sum, delta_tw, mode, clutch, w_l, w_r, slip1 if clutch == Clutch.C1 else slip2, traction=traction
    )


@settings(max_examples=900)
@given(*REQUESTS)
@example(TINY_LOCK, Mode.MODE_2B, Clutch.C1, 0.0, 0.0, 0.0, 0.0, NO_LIMIT)  # HiGHS's presolve called this LP infeasible
@example(SHIPPED, Mode.MODE_2A, Clutch.C1, 500.0, 500.0, 300.0, -300.0, (0.0, math.inf))  # a wheel that may not drive
def test_allocation_is_the_lexicographic_lp(
    axle: AxleParams,
    mode: Mode,
    clutch: Clutch,
    w_l: float,
    w_r: float,
    t_sum: float,
    delta_tw: float,
    traction: tuple[float, float],
) -> None:
    """Meet T_Σ first, then ΔT_w, then the least |T_c|, inside the motor, clutch and traction limits: the
    closed form equals linprog to 1e-6 of the scale."""
    got = allocate(axle, mode, clutch, w_l, w_r, t_sum, delta_tw, traction)
    want = reference(axle, mode, clutch, w_l, w_r, t_sum, delta_tw, traction)
    r = axle.ratios
    scale = r.i_w * 2.0 * axle.motor.t_max + abs(t_sum) + abs(delta_tw)
    t_wl, t_wr = wheel_torques(r, *want)
    s_want, d_want = t_wl + t_wr, t_wl - t_wr
    assert got.t_sum == pytest.approx(s_want, abs=1e-6 * scale)
    assert got.delta_tw == pytest.approx(d_want, abs=1e-6 * scale)
    assert (got.t_m_left, got.t_m_right, got.t_c1, got.t_c2) == pytest.approx(want, abs=1e-6 * scale)


@settings(max_examples=300)
@given(*REQUESTS)
def test_traction_only_inside_the_envelope(
    axle: AxleParams,
    mode: Mode,
    clutch: Clutch,
    w_l: float,
    w_r: float,
    t_sum: float,
    delta_tw: float,
    traction: tuple[float, float],
) -> None:
    """0 ≤ T_m ≤ T_lim(ω_m), 0 ≤ T_w ≤ its traction limit and |T_c| within capacity, whatever the request."""
    got = allocate(axle, mode, clutch, w_l, w_r, t_sum, delta_tw, traction)
    lim_l, lim_r = Allocator(axle, PARAMS).motor_limits(w_l, w_r)
    eps = 1e-9 * (1.0 + axle.ratios.i_w * axle.motor.t_max)
    assert -eps <= got.t_m_left <= lim_l + eps
    assert -eps <= got.t_m_right <= lim_r + eps
    t_wl, t_wr = wheel_torques(axle.ratios, got.t_m_left, got.t_m_right, got.t_c1, got.t_c2)
    assert t_wl >= -eps and t_wr >= -eps
    grip_only = mode == Mode.MODE_2B  # the overdriven wheel carries nothing whatever its limit
    if not (grip_only and clutch == Clutch.C2):
        assert t_wl <= traction[0] + eps
    if not (grip_only and clutch == Clutch.C1):
        assert t_wr <= traction[1] + eps
    cap = axle.clutch.capacity_lock if mode == Mode.MODE_2B else axle.clutch.capacity_slip
    assert abs(got.t_c1) <= cap + eps and abs(got.t_c2) <= cap + eps
    assert got.t_c1 == 0.0 or got.t_c2 == 0.0


@given(modes, clutches, speeds, speeds, st.floats(0.0, 1000.0), st.floats(-1000.0, 1000.0))
def test_c2_is_the_mirror_of_c1(
    mode: Mode, clutch: Clutch, w_l: float, w_r: float, t_sum: float, delta_tw: float
) -> None:
    """Swapping the sides (speeds, ΔT_w sign, clutch) swaps the commands (the mirror symmetry of eq. 15)."""
    other = Clutch.C2 if clutch == Clutch.C1 else Clutch.C1
    a = allocate(SHIPPED, mode, clutch, w_l, w_r, t_sum, delta_tw)
    b = allocate(SHIPPED, mode, other, w_r, w_l, t_sum, -delta_tw)
    assert (b.t_m_left, b.t_m_right, b.t_c1, b.t_c2) == pytest.approx((a.t_m_right, a.t_m_left, a.t_c2, a.t_c1))
    assert b.delta_tw == pytest.approx(-a.delta_tw, abs=1e-9)


@given(st.floats(0.0, 2.0))
def test_mode1_reaches_eq23(f: float) -> None:
    """Both motors in the constant-torque region: the largest |ΔT_w| at T_Σ is eq. 23, either way."""
    s = f * T_0
    want = float(delta_tw_max_mode1(s, T_0))
    for sign in (-1.0, 1.0):
        got = TABLE_3.allocate(s, sign * 1e4, Mode.MODE_1, Clutch.NONE, 100.0, 100.0)
        assert got.t_sum == pytest.approx(s, abs=1e-9 * T_0)
        assert got.delta_tw == pytest.approx(sign * want, abs=1e-9 * T_0)
        assert got.t_c1 == got.t_c2 == 0.0


@given(st.floats(0.0, 2.0))
def test_mode2a_reaches_eq30_with_eq32_clutch_torque(f: float) -> None:
    """C1 slipping the right way (ω_mL = ω_mR) reaches eq. 30 for a left turn with eq. 32's least T_c."""
    s = f * T_0
    want = float(delta_tw_max_mode2a(s, T_0, SHIPPED.ratios, SHIPPED.clutch.capacity_slip))
    slip1, _, mag1, _ = slip_speeds(SHIPPED, 500.0, 500.0)
    assert mag1 > 0.0  # λ > 1: the left split ring outruns the right output ring
    got = TABLE_3.allocate(s, -1e4, Mode.MODE_2A, Clutch.C1, 500.0, 500.0, slip1)
    assert got.t_sum == pytest.approx(s, abs=1e-9 * T_0)
    assert got.delta_tw == pytest.approx(-want, abs=1e-9 * T_0)
    need = float(clutch_torque_on_mode2a_boundary(s, T_0, SHIPPED.ratios))
    assert got.t_c1 == pytest.approx(need, abs=1e-9 * T_0)


def test_mode2a_gain_on_the_motor_limited_segment() -> None:
    """Above the knee A_con·T_0 = 1.59·T_0 Mode 2A gives G_tv = 3.86 times Mode 1's |ΔT_w| (eq. 31)."""
    s = 1.8 * T_0
    assert s > mode2a_knee(T_0, SHIPPED.ratios)
    slip1, _, _, _ = slip_speeds(SHIPPED, 800.0, 800.0)
    m1 = TABLE_3.allocate(s, -1e4, Mode.MODE_1, Clutch.NONE, 800.0, 800.0)
    m2 = TABLE_3.allocate(s, -1e4, Mode.MODE_2A, Clutch.C1, 800.0, 800.0, slip1)
    assert m2.delta_tw / m1.delta_tw == pytest.approx(3.865, abs=1e-3)
    assert m2.t_m_left == pytest.approx(SHIPPED.motor.t_max) and m2.t_m_right == pytest.approx(SHIPPED.motor.t_max)
    assert TABLE_3.feasible_delta_tw(s, -1.0, 800.0, 800.0) == pytest.approx((-m1.delta_tw, -m2.delta_tw))


def test_mode2a_wrong_slip_direction_adds_nothing() -> None:
    """C1 cannot help a right turn (ΔT_w > 0) when it slips the usual way: the Mode 1 boundary stays."""
    slip1, _, _, _ = slip_speeds(SHIPPED, 500.0, 500.0)
    s = 1.5 * T_0
    got = TABLE_3.allocate(s, 1e4, Mode.MODE_2A, Clutch.C1, 500.0, 500.0, slip1)
    assert got.t_c1 == 0.0
    assert got.delta_tw == pytest.approx(float(delta_tw_max_mode1(s, T_0)))


def test_mode2b_full_request_reaches_eq34() -> None:
    """Split-μ escape, C1 locked: both motors at T_m,max put (1 + λ)·T_0 = 2.70·T_0 on the left wheel."""
    got = TABLE_3.allocate(1e4, 0.0, Mode.MODE_2B, Clutch.C1, 50.0, 50.0 * SHIPPED.ratios.lam)
    want = wheel_torque_max_mode2b(SHIPPED.ratios, SHIPPED.motor.t_max, SHIPPED.clutch.capacity_lock)
    assert want / T_0 == pytest.approx(2.698, abs=1e-3)
    assert got.t_m_left == pytest.approx(SHIPPED.motor.t_max) and got.t_m_right == pytest.approx(SHIPPED.motor.t_max)
    t_wl, t_wr = wheel_torques(SHIPPED.ratios, got.t_m_left, got.t_m_right, got.t_c1, got.t_c2)
    assert t_wl == pytest.approx(want) and t_wr == pytest.approx(0.0, abs=1e-9)
    assert abs(got.t_c1) == pytest.approx(SHIPPED.motor.t_max / SHIPPED.ratios.kappa_o)
    assert abs(got.t_c1) <= SHIPPED.clutch.capacity_lock
    assert got.t_sum_saturated


def test_mode2b_lock_capacity_caps_the_overdriven_motor() -> None:
    """A lock capacity below T_m,max/κ_o caps the overdriven motor at κ_o·T_c,max(lock)."""
    weak = dataclasses.replace(SHIPPED, clutch=dataclasses.replace(SHIPPED.clutch, capacity_lock=50.0))
    got = Allocator(weak, PARAMS).allocate(1e4, 0.0, Mode.MODE_2B, Clutch.C2, 50.0, 50.0)
    assert got.t_m_right == pytest.approx(SHIPPED.motor.t_max)
    assert got.t_m_left == pytest.approx(SHIPPED.ratios.kappa_o * 50.0)
    assert abs(got.t_c2) == pytest.approx(50.0)


@pytest.mark.parametrize("clutch", [Clutch.C1, Clutch.C2])
@pytest.mark.parametrize("t_c", [-60.0, -30.0, 0.0, 10.0])
def test_mode2b_engaging_holds_the_traction_limit_through_the_slipping_clutch(clutch: Clutch, t_c: float) -> None:
    """While the lock engages, eq. 15 with the plates' own T_c: the gripping wheel gets its bound, no more.

    A bound below T_0 leaves the overdriven side's motor nothing beyond what the clutch moves (it
    would only spin the low-μ wheel up); the gripping side's motor makes up the bound minus what the
    clutch already puts on that wheel.
    """
    bound = 200.0
    traction = (bound, math.inf) if clutch == Clutch.C1 else (math.inf, bound)
    got = TABLE_3.allocate(1e4, 0.0, Mode.MODE_2B, clutch, 50.0, 50.0, traction=traction, clutch_torque=t_c)
    t_c1, t_c2 = (t_c, 0.0) if clutch == Clutch.C1 else (0.0, t_c)
    assert (got.t_c1, got.t_c2) == (t_c1, t_c2)
    t_wl, t_wr = wheel_torques(SHIPPED.ratios, got.t_m_left, got.t_m_right, got.t_c1, got.t_c2)
    gripping, overdriven = (t_wl, t_wr) if clutch == Clutch.C1 else (t_wr, t_wl)
    assert gripping == pytest.approx(bound)
    assert (got.t_m_right if clutch == Clutch.C1 else got.t_m_left) == 0.0
    assert overdriven == pytest.approx(SHIPPED.ratios.k2 * t_c)
    assert got.t_sum == pytest.approx(t_wl + t_wr) and got.delta_tw == pytest.approx(t_wl - t_wr)


@pytest.mark.parametrize("bound", [150.0, 400.0, math.inf])
def test_mode2b_engaging_with_the_lock_torque_is_the_lock(bound: float) -> None:
    """A clutch carrying exactly what the lock would (T_c = −T_mR/κ_o, eq. 34) gives the lock's allocation."""
    locked = TABLE_3.allocate(1e4, 0.0, Mode.MODE_2B, Clutch.C1, 50.0, 85.0, traction=(bound, math.inf))
    engaging = TABLE_3.allocate(
        1e4, 0.0, Mode.MODE_2B, Clutch.C1, 50.0, 85.0, traction=(bound, math.inf), clutch_torque=locked.t_c1
    )
    assert engaging.t_m_left == pytest.approx(locked.t_m_left) and engaging.t_m_right == pytest.approx(locked.t_m_right)
    assert engaging.t_sum == pytest.approx(locked.t_sum)


def test_mode2b_lock_holds_no_more_than_its_plates_at_the_normal_force() -> None:
    """A lock stuck at a low F_N holds K_c μ_s F_N (eqs. 41, 49): the overdriven motor is capped at κ_o times that."""
    held = TABLE_3.lock_capacity(1000.0)
    clutch = SHIPPED.clutch
    assert held == pytest.approx(clutch.torque_coefficient * clutch.mu_static * 1000.0) and held < clutch.capacity_lock
    assert TABLE_3.lock_capacity(1e6) == clutch.capacity_lock
    got = TABLE_3.allocate(1e4, 0.0, Mode.MODE_2B, Clutch.C1, 50.0, 85.0, clutch_limit=held)
    assert abs(got.t_c1) == pytest.approx(held)
    assert got.t_m_right == pytest.approx(SHIPPED.ratios.kappa_o * held)


def test_engaging_torque_is_eq46_at_the_normal_force_with_the_transfer_sign() -> None:
    for slip in (-20.0, -3.0, 3.0, 20.0):
        want = transfer_sign(SHIPPED.ratios, slip) * abs(slip_torque_of(SHIPPED.clutch, 3000.0, slip))
        assert TABLE_3.engaging_torque(3000.0, slip) == pytest.approx(want, rel=1e-12)
        assert want != 0.0
    assert TABLE_3.engaging_torque(3000.0, 0.0) == 0.0


def test_infeasible_request_gets_the_nearest_point_by_priority() -> None:
    """T_Σ* beyond 2T_0 in Mode 1: T_Σ = 2T_0 first, which leaves no ΔT_w at all."""
    got = TABLE_3.allocate(3.0 * T_0, -100.0, Mode.MODE_1, Clutch.NONE, 10.0, 10.0)
    assert got.t_sum == pytest.approx(2.0 * T_0)
    assert got.delta_tw == pytest.approx(0.0, abs=1e-9)
    assert got.t_sum_saturated and got.delta_tw_saturated and got.saturated


@pytest.mark.parametrize("mode", [Mode.SAFE, Mode.MODE_3])
def test_no_traction_in_safe_and_park(mode: Mode) -> None:
    got = TABLE_3.allocate(200.0, 10.0, mode, Clutch.BOTH, 10.0, 10.0)
    assert (got.t_m_left, got.t_m_right, got.t_c1, got.t_c2) == (0.0, 0.0, 0.0, 0.0)


def test_non_finite_request_counts_as_zero() -> None:
    got = TABLE_3.allocate(math.nan, math.inf, Mode.MODE_1, Clutch.NONE, 10.0, 10.0)
    assert (got.t_m_left, got.t_m_right) == (0.0, 0.0)
