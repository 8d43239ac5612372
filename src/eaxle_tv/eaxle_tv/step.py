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

The numeric part (everything but the mode queue and the stick-slip guard's lookup) is one
compiled call, :func:`control_step`, whose parameters and state are two float64 vectors
(:data:`N_PARAMS`, :data:`N_STATE` values); it calls the compiled functions the modules above
define, so the arithmetic is written once. :class:`ControlStep` calls its machine code directly
(:func:`eaxle_plant.jitcache.machine_code`: no per-call type dispatch).

A step takes its inputs as one positional tuple (:data:`Inputs`) and returns what the compiled
call returns: the values of the step's AxleCommand and of its TvStatus, each a tuple in its
message's field order (:class:`CommandValues`, :class:`StatusValues`), so that the node builds
both messages from them with no keyword call and no intermediate object. ``CommandValues._make``
and ``StatusValues._make`` name the values for a reader (tests, tools).

Only ``solve_time`` reads a clock, and only when given one (``clock``): the wall-clock time of the
compiled call; without a clock the result of a step depends on its inputs alone.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from eaxle_model.axle import AxleParams
from eaxle_model.modes import Clutch, Mode
from eaxle_params.schema import schema, spec
from eaxle_plant.jitcache import machine_code, stamp, stamped_njit
from eaxle_tv import clip as clip_module
from eaxle_tv import closedform, clutchcmd, traction, yawcontrol
from eaxle_tv.allocation import Allocator, AllocatorParams
from eaxle_tv.clutchcmd import ClutchCommandParams
from eaxle_tv.stickguard import StickGuard, StickGuardParams
from eaxle_tv.traction import TractionParams
from eaxle_tv.vehicle import VehicleModel
from eaxle_tv.yawcontrol import ReferenceParams, YawControlParams

NS = 1e-9

#: The modules whose functions the compiled step calls (their own stamps cover what they compile in).
COMPILED_IN = tuple({
    m.__name__: m
    for m in (closedform, yawcontrol, traction, clutchcmd, clip_module,
              *closedform.COMPILED_IN, *yawcontrol.COMPILED_IN, *clutchcmd.COMPILED_IN)
}.values())  # fmt: skip
_compiled = stamped_njit(stamp(COMPILED_IN, ()))
clip = _compiled(clip_module.clip)

#: Mode and clutch codes (ModeState's), frozen into the machine code and compared on the per-step path.
_SAFE_CODE, _MODE_1_CODE = int(Mode.SAFE), int(Mode.MODE_1)
_SLIP_CODE, _LOCK_CODE, _C1_CODE = int(Mode.MODE_2A), int(Mode.MODE_2B), int(Clutch.C1)

#: The state vector of the compiled step: the :class:`~eaxle_tv.yawcontrol.TvState` fields, the
#: :class:`~eaxle_tv.traction.WheelSlip` fields of the left and the right wheel, the
#: :class:`~eaxle_tv.clutchcmd.LeadState` fields, the last :class:`~eaxle_tv.allocation.Allocation`
#: and Mode 2A's feasible |ΔT_w| toward the last request (eq. 30).
TV, WHEEL_L, WHEEL_R, LEAD, LAST, REACH, N_STATE = 0, 4, 10, 16, 18, 26, 27
#: The parameter vector of the compiled step: the vectors of :mod:`eaxle_tv.closedform`,
#: :mod:`eaxle_tv.yawcontrol`, :mod:`eaxle_tv.traction` and :mod:`eaxle_tv.clutchcmd` end to end
#: (each function is handed its own slice), then the SAFE torque ramp (N·m/s).
ALLOC, YAW = 0, closedform.N_PARAMS
TRACTION = YAW + yawcontrol.N_PARAMS
CLUTCH_CMD = TRACTION + traction.N_PARAMS
RAMP = CLUTCH_CMD + clutchcmd.N_PARAMS
N_PARAMS = RAMP + 1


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
    report_solve_time: bool = spec("1", "publish the control step's wall-clock time (opt-in; false: 0, identical bags)")


class CommandValues(NamedTuple):
    """What one step commands: AxleCommand's fields after the header, in message order."""

    mode: int  # the mode the step ran in, a ModeState MODE_* code
    motor_torque_left: float  # T_mL*, N·m
    motor_torque_right: float  # T_mR*, N·m
    clutch_torque_c1: float  # T_c* of C1 in the static-mapping sign (eq. 15), N·m
    clutch_torque_c2: float  # T_c* of C2, N·m
    clutch_normal_force_c1: float  # F_N* of C1 (inverse of eq. 46, lead against eq. 44's lag), N
    clutch_normal_force_c2: float  # F_N* of C2, N
    clutch_lock_c1: bool
    clutch_lock_c2: bool
    t_sum_request: float  # T_Σ*, N·m
    delta_tw_request: float  # ΔT_w* of the yaw controller, N·m


class StatusValues(NamedTuple):
    """How the step got there: TvStatus's fields after the header, in message order."""

    yaw_rate_ref: float  # after lag and saturation, rad/s
    yaw_rate_ref_linear: float  # after lag, before saturation, rad/s
    yaw_rate_error: float  # yaw_rate_ref − measured, rad/s
    delta_tw_request: float  # ΔT_w*, N·m
    delta_tw_allocated: float  # ΔT_w the commands realize (eq. 19), N·m
    delta_tw_max_mode1: float  # feasible |ΔT_w| toward the request at T_Σ* (eq. 23), N·m
    delta_tw_max_mode2a: float  # (eq. 30), N·m
    t_sum: float  # T_Σ*, N·m
    t_sum_allocated: float  # T_Σ the commands realize (eq. 18), N·m
    saturated: bool  # the allocation could not meet (T_Σ*, ΔT_w*)
    solve_time: float  # s of wall clock for the compiled call (0 without a clock)


COMMAND_FIELDS, STATUS_FIELDS = CommandValues._fields, StatusValues._fields

#: One step's inputs, in this order: δ_f, T_Σ* (DriverInput); v_x, r (VehicleState); ω_mL, ω_mR,
#: Δω_c1, Δω_c2 (AxleState); a_x (VehicleState); ω_wL, ω_wR, T_sL, T_sR, F_N1, F_N2, locked C1,
#: locked C2 (AxleState). Units and signs: :meth:`ControlStep.step`.
Inputs = tuple[
    float, float, float, float, float, float, float, float, float, float, float, float, float, float, float,
    bool, bool,
]
_V_X, _SLIP_C1, _SLIP_C2 = 2, 6, 7
#: The inputs of a car at rest with open clutches (the warm-up call).
AT_REST: Inputs = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False, False)
N_INPUTS = len(AT_REST)

#: One step's outputs: the :class:`CommandValues` and the :class:`StatusValues`, as plain tuples.
Outputs = tuple[
    tuple[int, float, float, float, float, float, float, bool, bool, float, float],
    tuple[float, float, float, float, float, float, float, float, float, bool, float],
]


@_compiled
def control_step(
    p: NDArray[np.float64],
    s: NDArray[np.float64],
    mode: int,
    clutch: int,
    dt: float,
    clutch_limit: float,
    inputs: Inputs,
) -> Outputs:
    """Yaw control, traction control, allocation and clutch command in ``mode`` (module docstring).

    ``p`` is the parameter vector (:data:`N_PARAMS` values), ``s`` the state (:data:`N_STATE`
    values, updated in place); ``clutch_limit`` the stick-slip guard's bound on a slipping clutch's
    |T_c| (in Mode 2B, once locked, the lock's holding capacity at the measured normal force takes
    its place); ``inputs`` :data:`Inputs`. Returns :data:`Outputs` (``solve_time`` 0).
    """
    p_alloc, p_yaw = p[ALLOC:YAW], p[YAW:TRACTION]
    p_tc, p_cc = p[TRACTION:CLUTCH_CMD], p[CLUTCH_CMD:RAMP]
    (
        steer, t_sum, v_x, yaw_rate, omega_m_left, omega_m_right, slip_c1, slip_c2, a_x, wheel_left,
        wheel_right, shaft_left, shaft_right, normal_force_c1, normal_force_c2, locked_c1, locked_c2,
    ) = inputs  # fmt: skip
    last_t_sum, last_delta_tw = s[LAST + 4], s[LAST + 5]
    realized = last_delta_tw if mode != _SAFE_CODE else math.nan
    if mode == _MODE_1_CODE:  # Mode 1's request winds up to what 2A could give: what the supervisor reads
        realized = clip(s[TV + 2], -s[REACH], s[REACH])
    r_lag, integral, request, drive, r_ref, r_lin, error, d_req = yawcontrol.step(
        p_yaw, s[TV], s[TV + 1], s[TV + 2], s[TV + 3], steer, v_x, yaw_rate, dt, realized, last_t_sum
    )
    s[TV], s[TV + 1], s[TV + 2], s[TV + 3] = r_lag, integral, request, drive
    left = (s[WHEEL_L], s[WHEEL_L + 1], s[WHEEL_L + 2] != 0.0, s[WHEEL_L + 3], s[WHEEL_L + 4], s[WHEEL_L + 5])
    right = (s[WHEEL_R], s[WHEEL_R + 1], s[WHEEL_R + 2] != 0.0, s[WHEEL_R + 3], s[WHEEL_R + 4], s[WHEEL_R + 5])
    tc = traction.step(
        p_tc, left, right, v_x, a_x, yaw_rate, wheel_left, wheel_right, shaft_left, shaft_right,
        0.5 * (last_t_sum + last_delta_tw), 0.5 * (last_t_sum - last_delta_tw), dt,
    )  # fmt: skip
    s[WHEEL_L], s[WHEEL_L + 1], s[WHEEL_L + 2], s[WHEEL_L + 3], s[WHEEL_L + 4], s[WHEEL_L + 5] = tc[:6]
    s[WHEEL_R], s[WHEEL_R + 1], s[WHEEL_R + 2], s[WHEEL_R + 3], s[WHEEL_R + 4], s[WHEEL_R + 5] = tc[6:12]
    lim_l, lim_r = tc[16], tc[17]
    if mode == _SAFE_CODE:
        a = closedform.ramp_to_zero(p_alloc, s[LAST], s[LAST + 1], p[RAMP] * dt, t_sum, 0.0)
    else:
        slip = slip_c1 if clutch == _C1_CODE else slip_c2
        # Where the yaw controller acts, traction control takes drive torque away and leaves ΔT_w to
        # it; at a launch (below its speed) the allocation may move a capped wheel's share onto the
        # gripping one (select-high), and in 2B only the gripping wheel's bound applies anyway.
        launch = mode == _LOCK_CODE or abs(v_x) < p_yaw[yawcontrol.MIN_SPEED]
        drive_max = traction.drive_limit(lim_l, lim_r, d_req)
        drive_t = t_sum if launch else min(t_sum, drive_max)
        engaging = math.nan  # 2B before the plates stick: their own torque (eq. 46)
        if mode == _LOCK_CODE:
            f_n, locked = (normal_force_c1, locked_c1) if clutch == _C1_CODE else (normal_force_c2, locked_c2)
            if math.isfinite(f_n) and locked:
                clutch_limit = closedform.lock_capacity(p_alloc, f_n)  # what the stuck plates hold (eqs. 41, 49)
            elif math.isfinite(f_n):
                engaging = closedform.engaging_torque(p_alloc, f_n, slip)
        a = closedform.allocate(
            p_alloc, drive_t, d_req, mode, clutch, omega_m_left, omega_m_right, slip, lim_l, lim_r, clutch_limit,
            engaging,
        )  # fmt: skip
    s[LAST], s[LAST + 1], s[LAST + 2], s[LAST + 3] = a[0], a[1], a[2], a[3]
    s[LAST + 4], s[LAST + 5], s[LAST + 6], s[LAST + 7] = a[4], a[5], a[6], a[7]
    f1, f2, n1, n2, lock1, lock2 = clutchcmd.step(
        p_cc, s[LEAD], s[LEAD + 1], mode, clutch, a[2], a[3], slip_c1, slip_c2, dt
    )
    s[LEAD], s[LEAD + 1] = f1, f2
    mode1, mode2a = closedform.feasible_delta_tw(p_alloc, t_sum, d_req, omega_m_left, omega_m_right)
    s[REACH] = mode2a
    return (
        (mode, a[0], a[1], a[2], a[3], n1, n2, lock1, lock2, t_sum, d_req),
        (r_ref, r_lin, error, d_req, a[5], mode1, mode2a, t_sum, a[4], a[6] or a[7], 0.0),
    )  # fmt: skip


class ControlStep:
    """The allocator's state from step to step (module docstring)."""

    def __init__(self, p: AllocatorConfig, start_ns: int, clock: Callable[[], float] | None = None) -> None:
        self.allocator = Allocator(p.axle, p.allocation)
        self.stick_guard = StickGuard(p.axle, p.stick_guard)
        self.mode = _MODE_1_CODE  # the codes in force (ModeState's)
        self.clutch = int(Clutch.NONE)
        self.mode_ns = start_ns  # a ModeState is due within mode_timeout of the start
        self.modes: deque[tuple[int, int, int]] = deque()  # received, not yet in force
        self.last_ns: int | None = None
        self.state = state = np.zeros(N_STATE, dtype=np.float64)
        wheel = traction.WheelSlip()
        state[WHEEL_L : WHEEL_L + 6] = state[WHEEL_R : WHEEL_R + 6] = tuple(wheel)
        state[LAST : LAST + 8] = self.allocator.allocate(0.0, 0.0, Mode.SAFE, Clutch.NONE, 0.0, 0.0)
        self.params = np.concatenate((
            self.allocator.p, yawcontrol.parameters(p.vehicle, p.reference, p.yaw_control),
            traction.parameters(p.vehicle, p.traction), clutchcmd.parameters(p.axle.clutch, p.clutch_command),
            (p.safe_torque_ramp,),
        ))  # fmt: skip
        self._timeout_ns = round(p.mode_timeout / NS)
        self._clock = clock
        # compiled (or loaded from numba's cache) now, not within the first 1 kHz step
        self._compiled = machine_code(control_step, (self.params, state.copy(), _SAFE_CODE, 0, 0.0, math.inf, AT_REST))

    def mode_received(self, stamp_ns: int, mode: Mode, clutch: Clutch) -> None:
        """A ModeState stamped ``stamp_ns``: in force from the first step after it."""
        self.modes.append((stamp_ns, int(mode), int(clutch)))

    def step(self, now_ns: int, inputs: Inputs) -> Outputs:
        """The control step stamped ``now_ns``: its AxleCommand and TvStatus values (:data:`Outputs`).

        ``inputs`` (:data:`Inputs`; REP 103 signs, SI units): road-wheel angle δ_f (rad), the
        driver's T_Σ* (N·m), v_x (m/s), the measured yaw rate (rad/s), the motor speeds (rad/s), the
        clutch slips Δω_c1, Δω_c2 (eq. 47, rad/s), a_x (m/s²), the rear wheel speeds ω_wL, ω_wR
        (rad/s), half-shaft torques T_sL, T_sR (eq. 43, N·m) and the clutches' measured normal
        forces F_N (N; NaN: not measured) and lock states.
        """
        if len(inputs) != N_INPUTS or not isinstance(inputs, tuple):  # what the machine code cannot check
            raise TypeError(f"the inputs are a tuple of {N_INPUTS} values (Inputs), not {inputs!r}")
        modes = self.modes
        while modes and modes[0][0] < now_ns:
            self.mode_ns, self.mode, self.clutch = modes.popleft()
        dt = 0.0 if self.last_ns is None else (now_ns - self.last_ns) * NS
        self.last_ns = now_ns
        mode = self.mode if now_ns - self.mode_ns <= self._timeout_ns else _SAFE_CODE
        clutch = self.clutch
        cap = math.inf
        if mode == _SLIP_CODE:
            cap = self.stick_guard.torque_limit(inputs[_SLIP_C1 if clutch == _C1_CODE else _SLIP_C2], inputs[_V_X])
        clock = self._clock
        start = clock() if clock is not None else 0.0
        out = self._compiled(self.params, self.state, mode, clutch, dt, cap, inputs)
        if clock is not None:
            command, status = out
            out = command, (*status[:-1], clock() - start)
        return out
