"""The static mapping inverted: (T_Σ*, ΔT_w*) → (T_mL*, T_mR*, T_c*) (paper §3.2–3.4).

Traction only: 0 ≤ T_m ≤ T_lim(ω_m) per side (:mod:`eaxle_model.envelope` at the current motor
speeds), 0 ≤ T_wL ≤ T_wL,max and 0 ≤ T_wR ≤ T_wR,max (the traction control's slip limits,
:mod:`eaxle_tv.traction`; none: ∞). The priority is the paper's boundary definition (§3.3): first the
T_Σ nearest T_Σ*; at that T_Σ the ΔT_w nearest ΔT_w* (the largest |ΔT_w| toward the request when
the request is out of reach); among the remaining solutions the least |T_c| (least slip loss).
An infeasible request thus gets the nearest feasible point in that lexicographic order.

Mode by mode:

* Mode 1 (and a coupled mode without a valid clutch): T_c = 0, eq. 20.
* Mode 2A: one clutch slipping; its T_c has the sign the slip direction allows
  (:func:`eaxle_model.statics.transfer_sign`) and |T_c| ≤ min(T_c,max(slip), K_c μ_eq(Δω_c) F_N,max)
  (eq. 46); none at all below ``slip_speed_min``, where the direction is not known.
* Mode 2B: one clutch locked, the design case of §3.4: the wheel that the lock overdrives (the
  right one for C1) is on low adhesion and carries no torque, so T_Σ sits on the high-adhesion
  wheel, T_w,hi = i_w (T_m,hi + λ T_m,lo) (eq. 34). Both motors work toward their limits, the
  overdriven side last (least lock torque), with |T_c| = T_m,lo/κ_o ≤ T_c,max(lock). While the lock
  engages (the plates still slip) the clutch torque is eq. 46's at the measured normal force and
  slip, not a choice: eq. 15 holds with it, so the gripping wheel's traction limit counts what the
  clutch already moves onto it, and the overdriven side's motor gets only what the lock would
  give it within that limit (``clutch_torque``; :func:`eaxle_tv.closedform.solve_engaging_frame`).
* Mode 3 and SAFE: no motor torque; in SAFE the node ramps the previous commands down
  (:meth:`Allocator.ramp_to_zero`) instead of stepping them.

The closed forms that solve it in the frame of the active clutch, compiled, are
:mod:`eaxle_tv.closedform`; the tests hold them equal to ``scipy.optimize.linprog``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eaxle_model.axle import AxleParams
from eaxle_model.modes import Clutch, Mode
from eaxle_params.schema import schema, spec
from eaxle_tv import closedform


@schema
class AllocatorParams:
    """Allocator settings beyond the axle design."""

    slip_speed_min: float = spec(
        "rad/s",
        "below this |Δω_c| a Mode 2A clutch is given no torque (its direction is unknown near stick)",
        0.0,
        100.0,
    )


class Allocation(NamedTuple):
    """One allocation: commands and what they realize in the static mapping."""

    t_m_left: float  # T_mL*, N·m (≥ 0)
    t_m_right: float  # T_mR*, N·m (≥ 0)
    t_c1: float  # T_c of C1 in the static-mapping sign (positive moves torque left → right), N·m
    t_c2: float  # T_c of C2 in the static-mapping sign (positive moves torque right → left), N·m
    t_sum: float  # T_Σ the commands realize (eq. 18), N·m
    delta_tw: float  # ΔT_w the commands realize (eq. 19), N·m
    t_sum_saturated: bool  # T_Σ* could not be met
    delta_tw_saturated: bool  # ΔT_w* could not be met at the realized T_Σ

    @property
    def saturated(self) -> bool:
        """The request (T_Σ*, ΔT_w*) could not be met."""
        return self.t_sum_saturated or self.delta_tw_saturated


class Allocator:
    """Allocation for the mode and clutch the supervisor chose, at the current motor speeds."""

    def __init__(self, axle: AxleParams, params: AllocatorParams) -> None:
        self.p = closedform.parameters(axle, params.slip_speed_min)
        # compile (or load from numba's cache) now, not within the first 1 kHz step
        self.allocate(0.0, 0.0, Mode.MODE_1, Clutch.NONE, 0.0, 0.0)
        self.feasible_delta_tw(0.0, 0.0, 0.0, 0.0)
        self.ramp_to_zero(self.allocate(0.0, 0.0, Mode.SAFE, Clutch.NONE, 0.0, 0.0), 0.0, 0.0, 0.0)

    def motor_limits(self, omega_m_left: float, omega_m_right: float) -> tuple[float, float]:
        """T_lim of each motor at its current speed (the shared envelope, paper §5)."""
        return closedform.motor_limits(self.p, omega_m_left, omega_m_right)

    def slip_capacity(self, slip_speed: float) -> float:
        """|T_c| a clutch slipping at Δω_c ≠ 0 reaches: min(T_c,max(slip), K_c μ_eq(Δω_c) F_N,max) (eq. 46)."""
        return closedform.slip_capacity(self.p, slip_speed)

    def allocate(
        self,
        t_sum: float,
        delta_tw: float,
        mode: Mode,
        clutch: Clutch,
        omega_m_left: float,
        omega_m_right: float,
        slip_speed: float = 0.0,
        traction: tuple[float, float] = (math.inf, math.inf),
        clutch_limit: float = math.inf,
        clutch_torque: float = math.nan,
    ) -> Allocation:
        """Allocate (T_Σ*, ΔT_w*) in ``mode`` with ``clutch`` active; ``slip_speed`` is that clutch's Δω_c (eq. 47).

        The motor limits are :meth:`motor_limits` at ``omega_m_left``, ``omega_m_right``.
        ``traction``: upper bounds (T_wL,max, T_wR,max) ≥ 0 on the wheel torques, the traction
        control's slip limits (:mod:`eaxle_tv.traction`; ∞: none). In Mode 2B only the gripping
        wheel's applies (the overdriven one carries nothing).
        ``clutch_limit``: a further bound on a slipping clutch's |T_c|, N·m (the stick-slip guard's);
        in Mode 2B on the lock's (what the plates hold at the measured normal force, :meth:`lock_capacity`).
        ``clutch_torque``: in Mode 2B, the torque the active clutch carries while it engages, not yet
        locked (static-mapping sign, :meth:`engaging_torque`); the allocation then holds eq. 15 with
        it (the traction limit acting through the slipping clutch). NaN: locked, eq. 34.
        A non-finite request counts as zero (the supervisor reports it as implausible).
        """
        return Allocation._make(closedform.allocate(
            self.p, t_sum, delta_tw, int(mode), int(clutch), omega_m_left, omega_m_right, slip_speed,
            traction[0], traction[1], clutch_limit, clutch_torque,
        ))  # fmt: skip

    def lock_capacity(self, normal_force: float) -> float:
        """|T_c| a sticking clutch holds under the normal force F_N: min(K_c μ_s F_N, T_c,max(lock)) (eqs. 41, 49)."""
        return closedform.lock_capacity(self.p, normal_force)

    def engaging_torque(self, normal_force: float, slip_speed: float) -> float:
        """T_c (static-mapping sign) of a clutch slipping at Δω_c under the normal force F_N (eqs. 46, 47)."""
        return closedform.engaging_torque(self.p, normal_force, slip_speed)

    def feasible_delta_tw(
        self, t_sum: float, delta_tw: float, omega_m_left: float, omega_m_right: float
    ) -> tuple[float, float]:
        """Feasible |ΔT_w| toward ΔT_w* (sign 0 counts as +) at the T_Σ each mode reaches: (Mode 1, Mode 2A).

        Mode 1 is eq. 23 and Mode 2A eq. 30 with the slip capacity (the helping clutch, slipping
        the right way), both with the per-side envelopes at the current motor speeds.
        """
        return closedform.feasible_delta_tw(self.p, t_sum, delta_tw, omega_m_left, omega_m_right)

    def ramp_to_zero(self, previous: Allocation, step: float, t_sum: float, delta_tw: float) -> Allocation:
        """MODE_SAFE: both motor torques ``step`` N·m closer to zero than ``previous``, clutches open."""
        return Allocation._make(
            closedform.ramp_to_zero(self.p, previous.t_m_left, previous.t_m_right, step, t_sum, delta_tw)
        )
