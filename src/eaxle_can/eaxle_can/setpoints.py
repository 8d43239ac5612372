"""Axle setpoints in SI and the setpoint frames' signals.

The one place that says what the setpoint and mode signals of the DBC mean: the bridge turns an
AxleCommand into them, the ECU emulator turns accepted frames back into what the inverters and the
clutch actuator realize.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

#: Frame names (the DBC's), by side and role.
MOTOR_SETPOINTS = {"left": "MotorSetpointsLeft", "right": "MotorSetpointsRight"}
CLUTCH_SETPOINTS = "ClutchSetpoints"
MODE = "SupervisorMode"


class AxleSetpoint(NamedTuple):
    """The actuator part of an AxleCommand: motor torques T_m* (N·m), normal forces F_N* (N), lock requests.

    A named tuple: immutable, and built at a fraction of a frozen dataclass's cost.
    """

    motor_torque_left: float = 0.0
    motor_torque_right: float = 0.0
    clutch_normal_force_c1: float = 0.0
    clutch_normal_force_c2: float = 0.0
    clutch_lock_c1: bool = False
    clutch_lock_c2: bool = False
    motors_enabled: bool = False


#: Safe setpoints: inverters disabled at zero torque, both clutches open.
SAFE = AxleSetpoint()


class ModeBroadcast(NamedTuple):
    """The supervisor's decision as broadcast on the bus (eaxle_msgs/ModeState codes)."""

    mode: int = 0
    active_clutch: int = 0
    clutch_state: int = 0
    fault: int = 0
    forced: bool = False


#: The data signals of each VCU frame, in the order its ``*_values`` function gives them.
MOTOR_SIGNALS = ("InverterOn", "DcOn", "Enable", "ErrorReset", "TorqueCommand", "TorqueLimitPositive",
                 "TorqueLimitNegative")  # fmt: skip
CLUTCH_SIGNALS = ("LockC1", "LockC2", "Enable", "ErrorReset", "NormalForceC1", "NormalForceC2")
MODE_SIGNALS = ("Forced", "Mode", "ActiveClutch", "ClutchState", "Fault")


def motor_values(torque: float, torque_limit: float, enabled: bool) -> tuple[float, ...]:
    """Setpoints of one inverter (``MOTOR_SIGNALS``): power stage and DC bus on, torque within ±limit while enabled."""
    on = 1.0 if enabled else 0.0
    return (1.0, 1.0, on, 0.0, torque * on, torque_limit * on, -torque_limit * on)


def motor_signals(torque: float, torque_limit: float, enabled: bool) -> dict[str, float]:
    """:func:`motor_values` by signal name."""
    return dict(zip(MOTOR_SIGNALS, motor_values(torque, torque_limit, enabled), strict=True))


def clutch_values(lock_c1: bool, lock_c2: bool, normal_force_c1: float, normal_force_c2: float) -> tuple[float, ...]:
    """Setpoints of the clutch actuator (``CLUTCH_SIGNALS``): always enabled, an open clutch is commanded."""
    return (1.0 if lock_c1 else 0.0, 1.0 if lock_c2 else 0.0, 1.0, 0.0, normal_force_c1, normal_force_c2)


def clutch_signals(sp: AxleSetpoint) -> dict[str, float]:
    """:func:`clutch_values` of ``sp`` by signal name."""
    values = clutch_values(sp.clutch_lock_c1, sp.clutch_lock_c2, sp.clutch_normal_force_c1, sp.clutch_normal_force_c2)
    return dict(zip(CLUTCH_SIGNALS, values, strict=True))


def setpoint_signals(sp: AxleSetpoint, torque_limit: float) -> dict[str, dict[str, float]]:
    """The signals of every setpoint frame for ``sp``, by frame name."""
    return {
        MOTOR_SETPOINTS["left"]: motor_signals(sp.motor_torque_left, torque_limit, sp.motors_enabled),
        MOTOR_SETPOINTS["right"]: motor_signals(sp.motor_torque_right, torque_limit, sp.motors_enabled),
        CLUTCH_SETPOINTS: clutch_signals(sp),
    }


def mode_values(m: ModeBroadcast) -> tuple[float, ...]:
    """The signals of the mode broadcast (``MODE_SIGNALS``)."""
    return (float(m.forced), float(m.mode), float(m.active_clutch), float(m.clutch_state), float(m.fault))


def mode_signals(m: ModeBroadcast) -> dict[str, float]:
    """:func:`mode_values` by signal name."""
    return dict(zip(MODE_SIGNALS, mode_values(m), strict=True))


def motor_enabled(signals: Mapping[str, float]) -> bool:
    """An inverter produces torque only with its power stage, DC bus and controller all switched on."""
    return bool(signals["InverterOn"] and signals["DcOn"] and signals["Enable"])


def realized_torque(signals: Mapping[str, float] | None) -> float:
    """Torque an inverter realizes from its accepted setpoints: the command within its limits, else 0."""
    if signals is None or not motor_enabled(signals):
        return 0.0
    return min(max(signals["TorqueCommand"], signals["TorqueLimitNegative"]), signals["TorqueLimitPositive"])


def realized(
    left: Mapping[str, float] | None, right: Mapping[str, float] | None, clutch: Mapping[str, float] | None
) -> AxleSetpoint:
    """What the ECUs realize from their latest accepted setpoints (``None``: none, or timed out)."""
    c = clutch if clutch is not None and clutch["Enable"] else None
    return AxleSetpoint(
        motor_torque_left=realized_torque(left),
        motor_torque_right=realized_torque(right),
        clutch_normal_force_c1=0.0 if c is None else c["NormalForceC1"],
        clutch_normal_force_c2=0.0 if c is None else c["NormalForceC2"],
        clutch_lock_c1=c is not None and bool(c["LockC1"]),
        clutch_lock_c2=c is not None and bool(c["LockC2"]),
        motors_enabled=left is not None and right is not None and motor_enabled(left) and motor_enabled(right),
    )
