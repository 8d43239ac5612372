"""One control step of the allocator: the mode in force, yaw control, allocation, clutch commands.

:class:`ControlStep` is the allocator node's whole logic, pure and host-free:

* **Mode queue.** A ModeState stamped ``s`` applies from the first step after ``s`` (stamped
  strictly later), whatever order it arrived in relative to the step's other inputs; so a
  multi-process ROS 2 run applies a mode at the step the embedded run applies it.
* **Timeout → SAFE.** When the newest mode in force is older than ``mode_timeout`` at a step (or
  none arrived within ``mode_timeout`` of the start), the step runs in MODE_SAFE.
* **SAFE.** Both clutches open and the motor torque commands ramp to zero at ``safe_torque_ramp``
  per motor (:meth:`~eaxle_tv.allocation.Allocator.ramp_to_zero`); the yaw controller is told that
  nothing of its request was realized.
* Otherwise one yaw-controller step (paper §5.2, eq. 55; its anti-windup told what the axle
  realized of the last request, in Mode 1 what Mode 2A could have: eq. 30), one traction-control
  step (the slip limit of each driven wheel), one allocation in the mode in force (§3.2–3.4)
  within those limits and one clutch-command step (eqs. 44–46), as :mod:`eaxle_tv.yawcontrol`, :mod:`eaxle_tv.traction`,
  :mod:`eaxle_tv.allocation` and :mod:`eaxle_tv.clutchcmd` define them; in Mode 2A
  the allocation's clutch torque is also bounded by the stick-slip guard (:mod:`eaxle_tv.stickguard`).
  In Mode 2B, until the active clutch reports locked, the allocation takes the torque the slipping
  plates carry at the measured normal force and slip (eq. 46) instead of the lock's: while the
  lock engages the traction limit then acts on the torque the gripping wheel really gets. Once
  locked, the lock's torque is bounded by what the plates hold at the measured normal force
  (eqs. 41, 49): a lock that sticks before the actuator has reached F_N,max is not asked for more
  than it holds, so it does not break away and stick again (stick-slip while engaging).

Only ``solve_time`` reads a clock, and only when given one (``clock``): without it the result of
a step depends on its inputs alone.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import NamedTuple

from eaxle_model.axle import AxleParams
from eaxle_model.modes import Clutch, Mode
from eaxle_params.schema import schema, spec
from eaxle_tv.allocation import Allocation, Allocator, AllocatorParams
from eaxle_tv.clutchcmd import ClutchCommand, ClutchCommander, ClutchCommandParams, LeadState
from eaxle_tv.stickguard import StickGuard, StickGuardParams
from eaxle_tv.traction import TractionControl, TractionOutput, TractionParams, TractionState
from eaxle_tv.vehicle import VehicleModel
from eaxle_tv.yawcontrol import ReferenceParams, TvOutput, TvState, YawController, YawControlParams

NS = 1e-9
#: Enum members of the per-step path (a member lookup costs more than the comparison).
_SAFE, _INDEPENDENT, _SLIP, _LOCK, _C1 = Mode.SAFE, Mode.MODE_1, Mode.MODE_2A, Mode.MODE_2B, Clutch.C1


@schema
class AllocatorConfig:
    """Parameters of the ``allocator`` node (``config/allocator.yaml`` after the shared ``axle.yaml``)."""

    axle: AxleParams
    vehicle: VehicleModel
    reference: ReferenceParams
    yaw_control: YawControlParams
    allocation: AllocatorParams
    traction: TractionParams
    clutch_command: ClutchCommandParams
    stick_guard: StickGuardParams
    safe_torque_ramp: float = spec("N·m/s", "motor torque ramp to zero in MODE_SAFE, per motor", 1.0, 1.0e5)
    mode_timeout: float = spec("s", "no ModeState for this long counts as MODE_SAFE", 1.0e-3, 10.0)
    report_solve_time: bool = spec("1", "publish the allocation's wall-clock time (opt-in; false: 0, identical bags)")


class StepResult(NamedTuple):
    """What one step decided: the AxleCommand and TvStatus contents."""

    mode: Mode  # the mode the step ran in
    allocation: Allocation
    clutch: ClutchCommand
    tv: TvOutput
    traction: TractionOutput
    delta_tw_max_mode1: float  # feasible |ΔT_w| at the step's T_Σ* (eq. 23), N·m
    delta_tw_max_mode2a: float  # (eq. 30), N·m
    solve_time: float  # s of wall clock for the allocation (0 without a clock)


class ControlStep:
    """The allocator's state from step to step (module docstring)."""

    def __init__(self, p: AllocatorConfig, start_ns: int, clock: Callable[[], float] | None = None) -> None:
        self.allocator = Allocator(p.axle, p.allocation)
        self.controller = YawController(p.vehicle, p.reference, p.yaw_control)
        self.commander = ClutchCommander(p.axle.clutch, p.clutch_command)
        self.traction = TractionControl(p.vehicle, p.traction)
        self.stick_guard = StickGuard(p.axle, p.stick_guard)
        self.tv_state = TvState()
        self.traction_state = TractionState()
        self.lead_state = LeadState()
        self.mode = Mode.MODE_1
        self.clutch = Clutch.NONE
        self.mode_ns = start_ns  # a ModeState is due within mode_timeout of the start
        self.modes: deque[tuple[int, Mode, Clutch]] = deque()  # received, not yet in force
        self.last_ns: int | None = None
        self.allocation: Allocation = self.allocator.allocate(0.0, 0.0, Mode.SAFE, Clutch.NONE, 0.0, 0.0)
        self._timeout_ns = round(p.mode_timeout / NS)
        self._ramp = p.safe_torque_ramp
        self._yaw_speed = p.yaw_control.min_speed
        self._clock = clock
        self._reach = 0.0  # Mode 2A's feasible |ΔT_w| toward the last request (eq. 30), N·m

    def mode_received(self, stamp_ns: int, mode: Mode, clutch: Clutch) -> None:
        """A ModeState stamped ``stamp_ns``: in force from the first step after it."""
        self.modes.append((stamp_ns, mode, clutch))

    def step(
        self,
        now_ns: int,
        *,
        steer: float,
        t_sum: float,
        v_x: float,
        yaw_rate: float,
        omega_m_left: float,
        omega_m_right: float,
        slip_c1: float,
        slip_c2: float,
        a_x: float,
        wheel_left: float,
        wheel_right: float,
        shaft_left: float,
        shaft_right: float,
        normal_force_c1: float = math.nan,
        normal_force_c2: float = math.nan,
        locked_c1: bool = False,
        locked_c2: bool = False,
    ) -> StepResult:
        """The control step stamped ``now_ns``.

        Inputs (REP 103 signs, SI units): road-wheel angle δ_f (rad), the driver's T_Σ* (N·m),
        v_x (m/s), the measured yaw rate (rad/s), the motor speeds (rad/s), the clutch slips
        Δω_c1, Δω_c2 (eq. 47, rad/s), a_x (m/s²), the rear wheel speeds ω_wL, ω_wR (rad/s),
        half-shaft torques T_sL, T_sR (eq. 43, N·m) and the clutches' measured normal forces F_N
        (N; NaN: not measured) and lock states.
        """
        modes = self.modes
        while modes and modes[0][0] < now_ns:
            self.mode_ns, self.mode, self.clutch = modes.popleft()
        dt = 0.0 if self.last_ns is None else (now_ns - self.last_ns) * NS
        self.last_ns = now_ns
        mode = self.mode if now_ns - self.mode_ns <= self._timeout_ns else _SAFE
        clutch = self.clutch
        realized = self.allocation.delta_tw if mode != _SAFE else math.nan
        if mode == _INDEPENDENT:  # Mode 1's request winds up to what 2A could give: what the supervisor reads
            realized = min(max(self.tv_state.delta_tw, -self._reach), self._reach)
        self.tv_state, tv = self.controller.step(
            self.tv_state, steer, v_x, yaw_rate, dt, realized, self.allocation.t_sum
        )
        last = self.allocation
        self.traction_state, tc = self.traction.step(
            self.traction_state, v_x, a_x, yaw_rate, (wheel_left, wheel_right), (shaft_left, shaft_right),
            (0.5 * (last.t_sum + last.delta_tw), 0.5 * (last.t_sum - last.delta_tw)), dt,
        )  # fmt: skip
        w_left, w_right = omega_m_left, omega_m_right
        clock = self._clock
        start = clock() if clock is not None else 0.0
        if mode == _SAFE:
            a = self.allocator.ramp_to_zero(self.allocation, self._ramp * dt, t_sum, 0.0)
        else:
            slip = slip_c1 if clutch == _C1 else slip_c2
            cap = self.stick_guard.torque_limit(slip, v_x) if mode == _SLIP else math.inf
            # Where the yaw controller acts, traction control takes drive torque away and leaves ΔT_w to
            # it; at a launch (below its speed) the allocation may move a capped wheel's share onto the
            # gripping one (select-high), and in 2B only the gripping wheel's bound applies anyway.
            launch = mode == _LOCK or abs(v_x) < self._yaw_speed
            drive = t_sum if launch else min(t_sum, tc.drive_limit(tv.delta_tw_request))
            engaging = math.nan  # 2B before the plates stick: their own torque (eq. 46)
            if mode == _LOCK:
                f_n, locked = (normal_force_c1, locked_c1) if clutch == _C1 else (normal_force_c2, locked_c2)
                if math.isfinite(f_n) and locked:
                    cap = self.allocator.lock_capacity(f_n)  # what the stuck plates hold at F_N (eqs. 41, 49)
                elif math.isfinite(f_n):
                    engaging = self.allocator.engaging_torque(f_n, slip)
            a = self.allocator.allocate(
                drive, tv.delta_tw_request, mode, clutch, w_left, w_right, slip, tc.limits, cap, engaging
            )
        solve = clock() - start if clock is not None else 0.0
        self.allocation = a
        self.lead_state, cc = self.commander.step(
            self.lead_state, mode, clutch, a.t_c1, a.t_c2, slip_c1, slip_c2, dt
        )
        mode1, mode2a = self.allocator.feasible_delta_tw(t_sum, tv.delta_tw_request, w_left, w_right)
        self._reach = mode2a
        return StepResult(mode, a, cc, tv, tc, mode1, mode2a, solve)

