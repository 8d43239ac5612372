"""Static wheel-torque mapping (paper eqs. 11–19, 55)."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from eaxle_model.gears import Ratios
from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Clutch
from eaxle_model.statics import (
    clutch_slip_loss,
    helping_clutch,
    motor_torques,
    rear_yaw_moment,
    split_sum_difference,
    sum_difference,
    sum_difference_from_motors,
    transfer_sign,
    wheel_torques,
)

from .strategies import designs

torque = st.floats(0.0, 50.0)
clutch = st.floats(-300.0, 300.0)
speed = st.floats(1.0, 2000.0)


@given(designs(), torque, torque, clutch, clutch)
def test_eqs_18_19_are_eq_15_summed(r: Ratios, tml: float, tmr: float, tc1: float, tc2: float) -> None:
    wl, wr = wheel_torques(r, tml, tmr, tc1, tc2)
    s, d = sum_difference(wl, wr)
    s2, d2 = sum_difference_from_motors(r, tml, tmr, tc1, tc2)
    assert s == pytest.approx(s2, abs=1e-9)
    assert d == pytest.approx(d2, abs=1e-9)


@given(designs(), torque, torque, clutch, clutch)
def test_inverse(r: Ratios, tml: float, tmr: float, tc1: float, tc2: float) -> None:
    wl, wr = wheel_torques(r, tml, tmr, tc1, tc2)
    assert motor_torques(r, wl, wr, tc1, tc2) == pytest.approx((tml, tmr), abs=1e-9)
    assert split_sum_difference(*sum_difference(wl, wr)) == pytest.approx((wl, wr), abs=1e-9)


@given(designs(), torque, torque, st.floats(0.0, 300.0), speed, speed)
def test_virtual_power_balance(r: Ratios, tml: float, tmr: float, tc: float, wml: float, wmr: float) -> None:
    """Motor power = wheel power + clutch power T_c·(|ω_dL| − |ω_oR|), from the unit relations.

    The speeds come from the kinematics (eq. 2 and the final pair, eq. 7), not from the mapping,
    so this is the virtual-power balance (eqs. 11–13) closed over the axle with C1 carrying T_c.
    """
    wl, wr = wheel_torques(r, tml, tmr, tc, 0.0)
    omega_dl, _ = unit_speeds(r, wml)
    _, omega_or = unit_speeds(r, wmr)
    omega_wl = r.k_g * unit_speeds(r, wml)[1]
    omega_wr = r.k_g * omega_or
    p_motor = tml * wml + tmr * wmr
    p_wheel = wl * omega_wl + wr * omega_wr
    p_clutch = tc * (abs(omega_dl) - abs(omega_or))
    assert p_motor == pytest.approx(p_wheel + p_clutch, rel=1e-9, abs=1e-6)
    assert clutch_slip_loss(r, wml, wmr, tc, 0.0) == pytest.approx(p_clutch, rel=1e-9, abs=1e-9)


@given(designs(), torque, st.floats(1.0, 300.0))
def test_slipping_c1_moves_torque_left_to_right(r: Ratios, tm: float, tc: float) -> None:
    """C1 slip lowers T_wL by λ/κ_g·T_c, raises T_wR by T_c/κ_g, and costs T_Σ."""
    wl0, wr0 = wheel_torques(r, tm, tm)
    wl, wr = wheel_torques(r, tm, tm, tc, 0.0)
    assert wl < wl0 and wr > wr0
    assert (wl0 - wl) == pytest.approx(r.lam * (wr - wr0))
    s0, d0 = sum_difference(wl0, wr0)
    s, d = sum_difference(wl, wr)
    assert s < s0 and d < d0
    wl2, wr2 = wheel_torques(r, tm, tm, 0.0, tc)
    assert (wl2, wr2) == pytest.approx((wr, wl))  # C2 is the mirror image


def test_locked_c1_aggregates_onto_left_wheel() -> None:
    """Eq. 34 from eq. 15: with T_wR = 0, T_c = −i_w κ_g T_mR and T_wL = (1 + λ) i_w T_m."""
    r = Ratios(k_d=-30 / 111, k_o=-(30 * 18) / (39 * 87), k_g=-34 / 62)
    tm = 21.0
    tc = -r.i_w * r.kappa_g * tm
    wl, wr = wheel_torques(r, tm, tm, tc, 0.0)
    assert wr == pytest.approx(0.0, abs=1e-12)
    assert wl == pytest.approx((1.0 + r.lam) * r.i_w * tm)


def test_left_turn_needs_negative_delta_tw() -> None:
    assert rear_yaw_moment(-100.0, 1.2, 0.225) > 0
    assert rear_yaw_moment(-100.0, 1.2, 0.225) == pytest.approx(1.2 / 0.45 * 100.0)


@given(designs(), speed, speed, st.floats(1.0, 300.0))
def test_a_slipping_clutch_dissipates_whatever_the_speeds(r: Ratios, wml: float, wmr: float, tc: float) -> None:
    """T_c with transfer_sign's sign takes power out (eq. 48 ≥ 0), for C1 and C2 (eqs. 46–47)."""
    d_l, o_l = unit_speeds(r, wml)
    d_r, o_r = unit_speeds(r, wmr)
    t1 = transfer_sign(r, d_l - o_r) * tc  # Δω_c1 = ω_dL − ω_oR (eq. 47)
    t2 = transfer_sign(r, d_r - o_l) * tc
    assert clutch_slip_loss(r, wml, wmr, t1, 0.0) >= 0.0
    assert clutch_slip_loss(r, wml, wmr, 0.0, t2) >= 0.0


def test_the_helping_clutch_moves_delta_tw_toward_the_request() -> None:
    """C1 helps ΔT_w < 0 (a left turn), C2 helps ΔT_w > 0."""
    r = Ratios(k_d=-30 / 111, k_o=-(30 * 18) / (39 * 87), k_g=-34 / 62)
    _, d0 = sum_difference(*wheel_torques(r, 10.0, 10.0))
    _, d1 = sum_difference(*wheel_torques(r, 10.0, 10.0, 50.0, 0.0))
    _, d2 = sum_difference(*wheel_torques(r, 10.0, 10.0, 0.0, 50.0))
    assert helping_clutch(-1.0) == Clutch.C1 and d1 < d0
    assert helping_clutch(+1.0) == Clutch.C2 and d2 > d0
    assert helping_clutch(0.0) == Clutch.NONE
