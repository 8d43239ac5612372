# THIS FILE IS GENERATED from src/eaxle_msgs by `python -m eaxle_runtime.msggen`; DO NOT EDIT.
"""Typed message classes of the eaxle graph, one per ROS type (generated; see msggen)."""

# ruff: noqa: E501

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "CLASSES",
    "AxleCommand",
    "AxleState",
    "Clock",
    "DiagnosticArray",
    "DiagnosticStatus",
    "DriverInput",
    "Frame",
    "Header",
    "KeyValue",
    "ModeState",
    "SetMode",
    "SetMode_Request",
    "SetMode_Response",
    "Time",
    "TvStatus",
    "VehicleState",
]


@dataclass(slots=True, kw_only=True)
class Time:
    """builtin_interfaces/msg/Time."""

    sec: int = 0
    nanosec: int = 0
    __msgtype__: ClassVar[str] = "builtin_interfaces/msg/Time"


@dataclass(slots=True, kw_only=True)
class Header:
    """std_msgs/msg/Header."""

    stamp: Time = field(default_factory=Time)
    frame_id: str = ""
    __msgtype__: ClassVar[str] = "std_msgs/msg/Header"


@dataclass(slots=True, kw_only=True)
class Clock:
    """rosgraph_msgs/msg/Clock."""

    clock: Time = field(default_factory=Time)
    __msgtype__: ClassVar[str] = "rosgraph_msgs/msg/Clock"


@dataclass(slots=True, kw_only=True)
class Frame:
    """can_msgs/msg/Frame."""

    header: Header = field(default_factory=Header)
    id: int = 0
    is_rtr: bool = False
    is_extended: bool = False
    is_error: bool = False
    dlc: int = 0
    data: NDArray[np.uint8] | bytes = field(default_factory=lambda: np.zeros(8, dtype=np.uint8))
    __msgtype__: ClassVar[str] = "can_msgs/msg/Frame"


@dataclass(slots=True, kw_only=True)
class KeyValue:
    """diagnostic_msgs/msg/KeyValue."""

    key: str = ""
    value: str = ""
    __msgtype__: ClassVar[str] = "diagnostic_msgs/msg/KeyValue"


@dataclass(slots=True, kw_only=True)
class DiagnosticStatus:
    """diagnostic_msgs/msg/DiagnosticStatus."""

    level: int = 0
    name: str = ""
    message: str = ""
    hardware_id: str = ""
    values: list[KeyValue] = field(default_factory=list)
    OK: ClassVar[int] = 0
    WARN: ClassVar[int] = 1
    ERROR: ClassVar[int] = 2
    STALE: ClassVar[int] = 3
    __msgtype__: ClassVar[str] = "diagnostic_msgs/msg/DiagnosticStatus"


@dataclass(slots=True, kw_only=True)
class DiagnosticArray:
    """diagnostic_msgs/msg/DiagnosticArray."""

    header: Header = field(default_factory=Header)
    status: list[DiagnosticStatus] = field(default_factory=list)
    __msgtype__: ClassVar[str] = "diagnostic_msgs/msg/DiagnosticArray"


@dataclass(slots=True, kw_only=True)
class AxleCommand:
    """eaxle_msgs/msg/AxleCommand: Allocator output to the axle actuators (topic /eaxle/axle_cmd)."""

    header: Header = field(default_factory=Header)
    mode: int = 0  # commanded mode, a ModeState MODE_* code
    motor_torque_left: float = 0.0  # T_mL*, N·m (>= 0: traction quadrant)
    motor_torque_right: float = 0.0  # T_mR*, N·m (>= 0: traction quadrant)
    clutch_torque_c1: float = 0.0  # T_c* of C1 the allocator asks for, sign as AxleState, N·m
    clutch_torque_c2: float = 0.0  # T_c* of C2 the allocator asks for, sign as AxleState, N·m
    clutch_normal_force_c1: float = 0.0  # ball-ramp normal-force command F_N* of C1, N
    clutch_normal_force_c2: float = 0.0  # ball-ramp normal-force command F_N* of C2, N
    clutch_lock_c1: bool = False  # lock request for C1 (Mode 2B, Mode 3)
    clutch_lock_c2: bool = False  # lock request for C2 (Mode 2B, Mode 3)
    t_sum_request: float = 0.0  # T_sum* the driver asked for, N·m
    delta_tw_request: float = 0.0  # Delta T_w* = T_wL - T_wR the TV controller asked for, N·m
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/AxleCommand"


@dataclass(slots=True, kw_only=True)
class AxleState:
    """eaxle_msgs/msg/AxleState: Realized state of the dual-motor compound-planetary axle (topic /eaxle/axle_state)."""

    header: Header = field(default_factory=Header)
    mode: int = 0  # realized mode, a ModeState MODE_* code
    motor_speed_left: float = 0.0  # omega_mL, rad/s
    motor_speed_right: float = 0.0  # omega_mR, rad/s
    motor_torque_left: float = 0.0  # realized electromagnetic torque T_mL, mean over the last step, N·m
    motor_torque_right: float = 0.0  # realized electromagnetic torque T_mR, mean over the last step, N·m
    motor_torque_limit_left: float = 0.0  # envelope T_lim(omega_mL) the realized torque obeyed over the last step, N·m
    motor_torque_limit_right: float = 0.0  # envelope T_lim(omega_mR) the realized torque obeyed over the last step, N·m
    split_ring_speed_left: float = 0.0  # omega_dL, rad/s
    split_ring_speed_right: float = 0.0  # omega_dR, rad/s
    output_speed_left: float = 0.0  # omega_oL, rad/s
    output_speed_right: float = 0.0  # omega_oR, rad/s
    wheel_speed_left: float = 0.0  # rear-left wheel omega_wL, rad/s
    wheel_speed_right: float = 0.0  # rear-right wheel omega_wR, rad/s
    wheel_torque_left: float = 0.0  # T_wL from the static mapping of the realized T_m and T_c (eqs. 15, 20), N·m
    wheel_torque_right: float = 0.0  # T_wR from the static mapping of the realized T_m and T_c (eqs. 15, 20), N·m
    shaft_torque_left: float = 0.0  # half-shaft torque on the rear-left wheel T_sL = k_s phi + c_s dphi (eq. 43), N·m
    shaft_torque_right: float = 0.0  # half-shaft torque on the rear-right wheel T_sR (eq. 43), N·m
    clutch_torque_c1: float = 0.0  # T_c of C1 (d_L <-> o_R), positive from o_R toward d_L (paper §3.2), mean over the last step, N·m
    clutch_torque_c2: float = 0.0  # T_c of C2 (d_R <-> o_L), positive from o_L toward d_R (mirror), N·m
    clutch_slip_speed_c1: float = 0.0  # Delta omega_c1 = omega_dL - omega_oR (eq. 47), rad/s
    clutch_slip_speed_c2: float = 0.0  # Delta omega_c2 = omega_dR - omega_oL, rad/s
    clutch_normal_force_c1: float = 0.0  # realized ball-ramp normal force F_N of C1 (eq. 44), N
    clutch_normal_force_c2: float = 0.0  # realized ball-ramp normal force F_N of C2 (eq. 44), N
    clutch_locked_c1: bool = False  # C1 transmits through its lock coupling (eq. 49) and sticks
    clutch_locked_c2: bool = False  # C2 transmits through its lock coupling (eq. 49) and sticks
    clutch_slip_power: float = 0.0  # P_slip of both clutches (eq. 48), mean over the last step, W
    clutch_slip_power_c1: float = 0.0  # P_slip of C1, W
    clutch_slip_power_c2: float = 0.0  # P_slip of C2, W
    clutch_energy: float = 0.0  # slip energy of both clutches since the start, J
    clutch_energy_c1: float = 0.0  # slip energy of C1 since the start, J
    clutch_energy_c2: float = 0.0  # slip energy of C2 since the start, J
    clutch_temperature_c1: float = 0.0  # lumped temperature of C1's wet plate pack (heated by its slip power, cooled to the oil), °C
    clutch_temperature_c2: float = 0.0  # lumped temperature of C2's wet plate pack, °C
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/AxleState"


@dataclass(slots=True, kw_only=True)
class DriverInput:
    """eaxle_msgs/msg/DriverInput: Driver request, published by the plant's driver model (topic /eaxle/driver_input)."""

    header: Header = field(default_factory=Header)
    steer_angle: float = 0.0  # front road-wheel angle delta_f, rad (positive to the left, REP 103)
    torque_request: float = 0.0  # total rear wheel torque demand T_sum >= 0, N·m
    target_speed: float = 0.0  # speed the driver's PI controller holds, m/s (0 when a torque profile drives)
    park_request: bool = False  # true: hold the car (Mode 3 dual lock, granted only at standstill)
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/DriverInput"


@dataclass(slots=True, kw_only=True)
class ModeState:
    """eaxle_msgs/msg/ModeState: Supervisor decision (topic /eaxle/mode)."""

    header: Header = field(default_factory=Header)
    mode: int = 0  # MODE_* code
    active_clutch: int = 0  # CLUTCH_* code
    clutch_state: int = 0  # STATE_* code of the active clutch(es)
    fault: int = 0  # FAULT_* code (FAULT_NONE when healthy)
    forced: bool = False  # true while a forced mode (parameter or SetMode) overrides the logic
    time_in_mode: float = 0.0  # time since the last mode change, s
    reason: str = ""  # why the supervisor is in this mode, for people
    MODE_SAFE: ClassVar[int] = 0  # fault reaction: clutches open, motor torque ramped to zero
    MODE_1: ClassVar[int] = 1  # independent drive, both clutches open (DOF 2)
    MODE_2A: ClassVar[int] = 2  # one clutch in controlled slip (DOF 2)
    MODE_2B: ClassVar[int] = 3  # one clutch locked (DOF 1)
    MODE_3: ClassVar[int] = 4  # both clutches engaged: dual lock at standstill (parking hold)
    CLUTCH_NONE: ClassVar[int] = 0
    CLUTCH_C1: ClassVar[int] = 1  # C1 couples d_L with o_R
    CLUTCH_C2: ClassVar[int] = 2  # C2 couples d_R with o_L
    CLUTCH_BOTH: ClassVar[int] = 3
    STATE_OPEN: ClassVar[int] = 0
    STATE_SLIP: ClassVar[int] = 1
    STATE_LOCK: ClassVar[int] = 2
    FAULT_NONE: ClassVar[int] = 0
    FAULT_COMMAND_TIMEOUT: ClassVar[int] = 1  # inputs to the supervisor stopped arriving
    FAULT_CAN_TIMEOUT: ClassVar[int] = 2  # a CAN feedback frame timed out (from /diagnostics)
    FAULT_MOTOR: ClassVar[int] = 3  # an inverter reported an error (from /diagnostics)
    FAULT_ACTUATOR: ClassVar[int] = 4  # a clutch actuator reported an error (from /diagnostics)
    FAULT_IMPLAUSIBLE_INPUT: ClassVar[int] = 5  # NaN, infinite or out-of-range input
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/ModeState"


@dataclass(slots=True, kw_only=True)
class TvStatus:
    """eaxle_msgs/msg/TvStatus: Torque-vectoring controller and allocator status (topic /eaxle/tv_status)."""

    header: Header = field(default_factory=Header)
    yaw_rate_ref: float = 0.0  # yaw-rate reference after lag and adhesion saturation, rad/s
    yaw_rate_ref_linear: float = 0.0  # linear 2DOF reference before saturation, rad/s
    yaw_rate_error: float = 0.0  # yaw_rate_ref - measured yaw rate, rad/s
    delta_tw_request: float = 0.0  # Delta T_w* from the yaw-rate PI, N·m
    delta_tw_allocated: float = 0.0  # Delta T_w the allocation realizes in the static mapping, N·m
    delta_tw_max_mode1: float = 0.0  # Mode 1 feasible |Delta T_w| at the current T_sum (eq. 23), N·m
    delta_tw_max_mode2a: float = 0.0  # Mode 2A feasible |Delta T_w| at the current T_sum (eq. 30), N·m
    t_sum: float = 0.0  # T_sum* requested by the driver, N·m
    t_sum_allocated: float = 0.0  # T_sum the allocation realizes in the static mapping, N·m
    saturated: bool = False  # the allocation could not meet (T_sum*, Delta T_w*)
    solve_time: float = 0.0  # allocator computation time for this step, s (wall clock)
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/TvStatus"


@dataclass(slots=True, kw_only=True)
class VehicleState:
    """eaxle_msgs/msg/VehicleState: Planar vehicle state and per-wheel tire quantities (topic /eaxle/vehicle_state)."""

    header: Header = field(default_factory=Header)
    x: float = 0.0  # position in the world frame, m
    y: float = 0.0  # position in the world frame, m
    yaw: float = 0.0  # heading, rad
    vx: float = 0.0  # longitudinal speed in the body frame, m/s
    vy: float = 0.0  # lateral speed in the body frame, m/s
    yaw_rate: float = 0.0  # yaw rate r, rad/s
    ax: float = 0.0  # longitudinal acceleration in the body frame, m/s^2
    ay: float = 0.0  # lateral acceleration in the body frame, m/s^2
    steer_angle: float = 0.0  # realized front road-wheel angle, rad
    distance: float = 0.0  # distance travelled along the path, m
    wheel_speed_fl: float = 0.0  # wheel spin speed, rad/s (positive rolling forward)
    wheel_speed_fr: float = 0.0  # wheel spin speed, rad/s
    wheel_speed_rl: float = 0.0  # wheel spin speed, rad/s
    wheel_speed_rr: float = 0.0  # wheel spin speed, rad/s
    normal_load_fl: float = 0.0  # tire normal load F_z, N
    normal_load_fr: float = 0.0  # tire normal load F_z, N
    normal_load_rl: float = 0.0  # tire normal load F_z, N
    normal_load_rr: float = 0.0  # tire normal load F_z, N
    slip_ratio_fl: float = 0.0  # longitudinal slip kappa, 1
    slip_ratio_fr: float = 0.0  # longitudinal slip kappa, 1
    slip_ratio_rl: float = 0.0  # longitudinal slip kappa, 1
    slip_ratio_rr: float = 0.0  # longitudinal slip kappa, 1
    slip_angle_fl: float = 0.0  # tire slip angle alpha, rad
    slip_angle_fr: float = 0.0  # tire slip angle alpha, rad
    slip_angle_rl: float = 0.0  # tire slip angle alpha, rad
    slip_angle_rr: float = 0.0  # tire slip angle alpha, rad
    fx_fl: float = 0.0  # longitudinal tire force in the wheel frame, N
    fx_fr: float = 0.0  # longitudinal tire force in the wheel frame, N
    fx_rl: float = 0.0  # longitudinal tire force in the wheel frame, N
    fx_rr: float = 0.0  # longitudinal tire force in the wheel frame, N
    fy_fl: float = 0.0  # lateral tire force in the wheel frame, N
    fy_fr: float = 0.0  # lateral tire force in the wheel frame, N
    fy_rl: float = 0.0  # lateral tire force in the wheel frame, N
    fy_rr: float = 0.0  # lateral tire force in the wheel frame, N
    mu_fl: float = 0.0  # road friction coefficient under the tire, 1
    mu_fr: float = 0.0  # road friction coefficient under the tire, 1
    mu_rl: float = 0.0  # road friction coefficient under the tire, 1
    mu_rr: float = 0.0  # road friction coefficient under the tire, 1
    __msgtype__: ClassVar[str] = "eaxle_msgs/msg/VehicleState"


@dataclass(slots=True, kw_only=True)
class SetMode_Request:
    """eaxle_msgs/srv/SetMode_Request: Force the supervisor into a mode (the paper's fixed-mode comparisons) or release it."""

    mode: int = 0  # a ModeState MODE_* code, or MODE_AUTO
    clutch: int = 0  # a ModeState CLUTCH_* code (C1 or C2 for Modes 2A/2B; ignored otherwise)
    MODE_AUTO: ClassVar[int] = 255  # release a forced mode: the supervisor decides again
    __msgtype__: ClassVar[str] = "eaxle_msgs/srv/SetMode_Request"


@dataclass(slots=True, kw_only=True)
class SetMode_Response:
    """eaxle_msgs/srv/SetMode_Response: Force the supervisor into a mode (the paper's fixed-mode comparisons) or release it."""

    accepted: bool = False  # false when the request is not a valid combination
    reason: str = ""  # why it was accepted or refused
    __msgtype__: ClassVar[str] = "eaxle_msgs/srv/SetMode_Response"


class SetMode:
    """eaxle_msgs/srv/SetMode: Force the supervisor into a mode (the paper's fixed-mode comparisons) or release it."""

    Request: ClassVar[type[SetMode_Request]] = SetMode_Request
    Response: ClassVar[type[SetMode_Response]] = SetMode_Response
    __srvtype__: ClassVar[str] = "eaxle_msgs/srv/SetMode"


#: Every class by its ROS type name.
CLASSES: dict[str, type[Any]] = {
    "builtin_interfaces/msg/Time": Time,
    "std_msgs/msg/Header": Header,
    "rosgraph_msgs/msg/Clock": Clock,
    "can_msgs/msg/Frame": Frame,
    "diagnostic_msgs/msg/KeyValue": KeyValue,
    "diagnostic_msgs/msg/DiagnosticStatus": DiagnosticStatus,
    "diagnostic_msgs/msg/DiagnosticArray": DiagnosticArray,
    "eaxle_msgs/msg/AxleCommand": AxleCommand,
    "eaxle_msgs/msg/AxleState": AxleState,
    "eaxle_msgs/msg/DriverInput": DriverInput,
    "eaxle_msgs/msg/ModeState": ModeState,
    "eaxle_msgs/msg/TvStatus": TvStatus,
    "eaxle_msgs/msg/VehicleState": VehicleState,
    "eaxle_msgs/srv/SetMode_Request": SetMode_Request,
    "eaxle_msgs/srv/SetMode_Response": SetMode_Response,
    "eaxle_msgs/srv/SetMode": SetMode,
}
