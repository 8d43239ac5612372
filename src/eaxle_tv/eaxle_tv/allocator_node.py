"""The ``allocator`` node: yaw control, allocation and clutch commands on every plant step.

Each ``AXLE_STATE`` together with the ``VEHICLE_STATE`` (v_x, yaw rate) and ``DRIVER_INPUT`` (δ_f,
T_Σ*) of the same stamp, taken by an exact-time synchronizer (:class:`~eaxle_runtime.sync.ExactTime`:
in whatever order they come; a stream that stopped holds a step up only until the next AxleState),
is one :meth:`~eaxle_tv.step.ControlStep.step`; its result goes out as ``AXLE_CMD`` and
``TV_STATUS``, stamped with the step. ``MODE`` feeds the step's mode queue (a ModeState stamped
``s`` applies from the first step after ``s``; none for ``mode_timeout`` counts as MODE_SAFE).
Both rules are what the embedded graph's FIFO order gives, so a multi-process ROS 2 run computes
what the embedded run computes. A VehicleState or DriverInput that never arrived reads as the
message's defaults (zeros).

Per step the node reads the three messages' fields into one positional tuple and builds both
messages from the step's two value tuples with the host's ``stamped`` builders (no keyword call).

``ros2 run eaxle_tv allocator``
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import ClassVar

from eaxle_model.axle import default_file
from eaxle_model.modes import Clutch, Mode
from eaxle_runtime.host import Host, package_file
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE, DRIVER_INPUT, MODE, TV_STATUS, VEHICLE_STATE
from eaxle_runtime.messages import AxleCommand, AxleState, DriverInput, ModeState, TvStatus, VehicleState
from eaxle_runtime.sync import ExactTime, stamp_ns
from eaxle_tv.step import COMMAND_FIELDS, STATUS_FIELDS, AllocatorConfig, ControlStep

#: What a stream that never delivered reads as (every field its default: zero).
_NO_VEHICLE, _NO_DRIVER = VehicleState(), DriverInput()


class AllocatorNode:
    """AxleState (+ VehicleState, DriverInput) → :class:`~eaxle_tv.step.ControlStep` → AxleCommand and TvStatus."""

    NAME: ClassVar[str] = "allocator"
    DEFAULTS: ClassVar[tuple[Path, ...]] = (default_file(), package_file("eaxle_tv", "config/allocator.yaml"))

    def __init__(self, host: Host) -> None:
        self.host = host
        self.p = p = host.parameters(AllocatorConfig)
        self.control = ControlStep(p, host.now_ns(), time.perf_counter if p.report_solve_time else None)
        self.pub_cmd = AXLE_CMD.advertise(host)
        self.pub_status = TV_STATUS.advertise(host)
        # what the per-step path calls, bound once
        self._step, self._header = self.control.step, host.types.header
        self._command = host.types.stamped(AxleCommand, COMMAND_FIELDS)
        self._status = host.types.stamped(TvStatus, STATUS_FIELDS)
        self._publish_command, self._publish_status = self.pub_cmd.publish, self.pub_status.publish
        MODE.subscribe(host, self.on_mode)
        ExactTime(host, AXLE_STATE, (VEHICLE_STATE, DRIVER_INPUT), self.on_step)

    def on_mode(self, msg: ModeState) -> None:
        """The supervisor's mode and active clutch, in force from the next step on."""
        self.control.mode_received(stamp_ns(msg), Mode(msg.mode), Clutch(msg.active_clutch))

    def on_step(self, axle: AxleState, vehicle: VehicleState | None, driver: DriverInput | None) -> None:
        """One control step, stamped with the plant's step."""
        now = stamp_ns(axle)
        v = _NO_VEHICLE if vehicle is None else vehicle
        d = _NO_DRIVER if driver is None else driver
        command, status = self._step(now, (
            d.steer_angle, d.torque_request, v.vx, v.yaw_rate, axle.motor_speed_left, axle.motor_speed_right,
            axle.clutch_slip_speed_c1, axle.clutch_slip_speed_c2, v.ax, axle.wheel_speed_left,
            axle.wheel_speed_right, axle.shaft_torque_left, axle.shaft_torque_right, axle.clutch_normal_force_c1,
            axle.clutch_normal_force_c2, axle.clutch_locked_c1, axle.clutch_locked_c2,
        ))  # fmt: skip
        header = self._header(now)
        self._publish_command(self._command(header, command))
        self._publish_status(self._status(header, status))

    def close(self) -> None:
        """Nothing to release."""
