"""Wheel-end static torque mapping with the cross-axle clutch branches (paper §3.2).

Traction-quadrant magnitudes: T_m ≥ 0 are motor torques, T_w the wheel-end torques, T_c the clutch
torques. For C1 (d_L ↔ o_R) T_c is positive from the right output toward the left split ring: the
left unit carries it at its split ring, the right output receives it. C2 (d_R ↔ o_L) is the mirror.
Every function works on floats and, elementwise, on numpy arrays.

The sign convention ΔT_w = T_wL − T_wR (eq. 17) is written here once: a positive yaw moment (left
turn, REP 103) needs ΔT_w < 0 (eq. 55).
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from eaxle_model.gears import Ratios
from eaxle_model.modes import Clutch

Num = TypeVar("Num", float, NDArray[np.float64])


def wheel_torques(
    r: Ratios, t_m_left: Num, t_m_right: Num, t_c1: Num | float = 0.0, t_c2: Num | float = 0.0
) -> tuple[Num, Num]:
    """(T_wL, T_wR) from motor and clutch torques (eqs. 14–15; eq. 20 with T_c = 0).

    C1: T_wL = i_w T_mL − k_1 T_c1, T_wR = i_w T_mR + k_2 T_c1 (eq. 15, k_1 = λ/κ_g, k_2 = 1/κ_g);
    C2 mirrors it. Both clutches add (Mode 3 dual slip).
    """
    return wheel_torques_of(r.i_w, r.k1, r.k2, t_m_left, t_m_right, t_c1, t_c2)


def wheel_torques_of(
    i_w: float, k_1: float, k_2: float, t_m_left: Num, t_m_right: Num, t_c1: Num | float, t_c2: Num | float
) -> tuple[Num, Num]:
    """(T_wL, T_wR) of eqs. 14–15 with the ratios i_w, k_1, k_2 given as numbers (what compiled code calls)."""
    t_w_left = i_w * t_m_left - k_1 * t_c1 + k_2 * t_c2
    t_w_right = i_w * t_m_right + k_2 * t_c1 - k_1 * t_c2
    return t_w_left, t_w_right


def motor_torques(
    r: Ratios, t_w_left: Num, t_w_right: Num, t_c1: Num | float = 0.0, t_c2: Num | float = 0.0
) -> tuple[Num, Num]:
    """Inverse of :func:`wheel_torques` for known clutch torques: (T_mL, T_mR)."""
    t_m_left = (t_w_left + r.k1 * t_c1 - r.k2 * t_c2) / r.i_w
    t_m_right = (t_w_right - r.k2 * t_c1 + r.k1 * t_c2) / r.i_w
    return t_m_left, t_m_right


def sum_difference(t_w_left: Num, t_w_right: Num) -> tuple[Num, Num]:
    """T_Σ = T_wL + T_wR and ΔT_w = T_wL − T_wR (eq. 17)."""
    return t_w_left + t_w_right, t_w_left - t_w_right


def split_sum_difference(t_sum: Num, delta_tw: Num) -> tuple[Num, Num]:
    """(T_wL, T_wR) from (T_Σ, ΔT_w), the inverse of eq. 17."""
    return 0.5 * (t_sum + delta_tw), 0.5 * (t_sum - delta_tw)


def sum_difference_from_motors(
    r: Ratios, t_m_left: Num, t_m_right: Num, t_c1: Num | float = 0.0, t_c2: Num | float = 0.0
) -> tuple[Num, Num]:
    """T_Σ = i_w(T_mL + T_mR) + (k_2 − k_1)T_c, ΔT_w = i_w(T_mL − T_mR) − (k_1 + k_2)T_c (eqs. 18–19).

    For C1; C2 enters with ΔT_w's clutch term of the opposite sign. k_2 − k_1 < 0: slip dissipates.
    """
    t_sum = r.i_w * (t_m_left + t_m_right) + (r.k2 - r.k1) * (t_c1 + t_c2)
    delta_tw = r.i_w * (t_m_left - t_m_right) - (r.k1 + r.k2) * (t_c1 - t_c2)
    return t_sum, delta_tw


def clutch_slip_loss(r: Ratios, omega_m_left: Num, omega_m_right: Num, t_c1: Num, t_c2: Num) -> Num:
    """Power the clutches take out of the static mapping: T_c1(|ω_dL| − |ω_oR|) + T_c2(|ω_dR| − |ω_oL|).

    Motor power − wheel power equals this for every (T_m, T_c) and kinematically consistent
    speeds: the virtual-power balance of each unit (eqs. 11–13) closed over the axle.
    """
    slip1 = r.kappa_d * omega_m_left - r.kappa_o * omega_m_right
    slip2 = r.kappa_d * omega_m_right - r.kappa_o * omega_m_left
    return t_c1 * slip1 + t_c2 * slip2


def rear_yaw_moment(delta_tw: Num, track: float, wheel_radius: float) -> Num:
    """Yaw moment of the rear wheel-torque difference, M_z = −(t_r/(2 R_w)) ΔT_w (eq. 55).

    Positive counter-clockwise from above (REP 103): a left turn needs ΔT_w < 0.
    """
    return -(track / (2.0 * wheel_radius)) * delta_tw


# ---- which way a slipping clutch moves torque (eqs. 15–19, 46–47) ----------------------
# A slipping friction clutch carries torque of one sign only: it brakes the member that turns faster
# (by magnitude) and drives the slower one, so its loss T_c·(|ω_d| − |ω_o|) is never negative
# (clutch_slip_loss). In this module's convention a positive T_c1 moves torque from the left wheel to
# the right one (ΔT_w falls, a left turn), a positive T_c2 from the right wheel to the left one.


def transfer_sign(r: Ratios, slip_speed: float) -> float:
    """Sign (+1, −1, 0) of the static-mapping T_c a clutch slipping at Δω_c can carry.

    Δω_c1 = ω_dL − ω_oR (eq. 47) in signed speeds; Δω_c2 = ω_dR − ω_oL. Driving forward, both rings
    turn with the sign of k_d (k_d and k_o are both negative, eq. 6), so |ω_d| − |ω_o| = sgn(k_d)·Δω_c
    and T_c has that sign: for the Table 3 axle T_c1 > 0 needs Δω_c1 < 0, i.e. |ω_dL| > |ω_oR|,
    which holds while ω_wR/ω_wL < λ.
    """
    return transfer_sign_of(r.k_d, slip_speed)


def transfer_sign_of(k_d: float, slip_speed: float) -> float:
    """:func:`transfer_sign` from the ratio k_d alone (plain arithmetic, for compiled callers)."""
    if slip_speed == 0.0:
        return 0.0
    magnitude_slip = slip_speed if k_d > 0.0 else -slip_speed
    return 1.0 if magnitude_slip > 0.0 else -1.0


def helping_clutch(delta_tw: float) -> Clutch:
    """The clutch whose positive T_c moves ΔT_w toward ``delta_tw`` (eq. 19).

    C1 lowers ΔT_w = T_wL − T_wR (a left turn, positive yaw moment, eq. 55); C2 raises it.
    """
    if delta_tw < 0.0:
        return Clutch.C1
    if delta_tw > 0.0:
        return Clutch.C2
    return Clutch.NONE
