"""Axle setpoints in SI and the setpoint frames' signals.

The one place that says what the setpoint and mode signals of the DBC mean: the bridge turns an
AxleCommand into them, the ECU emulator turns accepted frames back into what the inverters and the
clutch actuator realize.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

from eaxle_can.expressions import function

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


#: What each VCU frame's data signals carry, by signal in the order its ``*_values`` function gives
#: them: a Python expression of that function's arguments. The one definition: ``*_values`` evaluate
#: it (:func:`eaxle_can.expressions.function`), the bridge's send timer binds it to its AxleCommand and
#: compiles it (:mod:`eaxle_can.sendplan`). A disabled inverter gets zero torque within zero limits.
MOTOR_EXPRESSIONS = {
    "InverterOn": "1.0",
    "DcOn": "1.0",
    "Enable": "1.0 if enabled else 0.0",
    "ErrorReset": "0.0",
    "TorqueCommand": "torque * (1.0 if enabled else 0.0)",
    "TorqueLimitPositive": "torque_limit * (1.0 if enabled else 0.0)",
    "TorqueLimitNegative": "-torque_limit * (1.0 if enabled else 0.0)",
}
#: The clutch actuator is always enabled: an open clutch is commanded (zero normal force, no lock).
CLUTCH_EXPRESSIONS = {
    "LockC1": "1.0 if lock_c1 else 0.0",
    "LockC2": "1.0 if lock_c2 else 0.0",
    "Enable": "1.0",
    "ErrorReset": "0.0",
    "NormalForceC1": "normal_force_c1",
    "NormalForceC2": "normal_force_c2",
}
MODE_EXPRESSIONS = {
    "Forced": "float(forced)",
    "Mode": "float(mode)",
    "ActiveClutch": "float(active_clutch)",
    "ClutchState": "float(clutch_state)",
    "Fault": "float(fault)",
}
#: The arguments of each ``*_values`` function, which its expressions read.
MOTOR_INPUTS = ("torque", "torque_limit", "enabled")
CLUTCH_INPUTS = ("lock_c1", "lock_c2", "normal_force_c1", "normal_force_c2")
MODE_INPUTS = ModeBroadcast._fields
#: The data signals of each VCU frame, in the order its ``*_values`` function gives them.
MOTOR_SIGNALS = tuple(MOTOR_EXPRESSIONS)
CLUTCH_SIGNALS = tuple(CLUTCH_EXPRESSIONS)
MODE_SIGNALS = tuple(MODE_EXPRESSIONS)

_motor = function(tuple(MOTOR_EXPRESSIONS.values()), MOTOR_INPUTS)
_clutch = function(tuple(CLUTCH_EXPRESSIONS.values()), CLUTCH_INPUTS)
_mode = function(tuple(MODE_EXPRESSIONS.values()), MODE_INPUTS)


def motor_values(torque: float, torque_limit: float, enabled: bool) -> tuple[float, ...]:
    """Setpoints of one inverter (``MOTOR_SIGNALS``): power stage and DC bus on, torque within ±limit while enabled."""
    return _motor(torque, torque_limit, enabled)


def motor_signals(torque: float, torque_limit: float, enabled: bool) -> dict[str, float]:
    """:func:`motor_values` by signal name."""
    return dict(zip(MOTOR_SIGNALS, motor_values(torque, torque_limit, enabled), strict=True))


def clutch_values(lock_c1: bool, lock_c2: bool, normal_force_c1: float, normal_force_c2: float) -> tuple[float, ...]:
    """Setpoints of the clutch actuator (``CLUTCH_SIGNALS``): always enabled, an open clutch is commanded."""
    return _clutch(lock_c1, lock_c2, normal_force_c1, normal_force_c2)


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
    return _mode(*m)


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
