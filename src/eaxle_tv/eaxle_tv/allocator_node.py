"""The ``allocator`` node: yaw control, allocation and clutch commands on every plant step.

Each ``AXLE_STATE`` together with the ``VEHICLE_STATE`` (v_x, yaw rate) and ``DRIVER_INPUT`` (δ_f,
T_Σ*) of the same stamp, taken by an exact-time synchronizer (:class:`~eaxle_runtime.sync.ExactTime`:
in whatever order they come; a stream that stopped holds a step up only until the next AxleState),
is one :meth:`~eaxle_tv.step.ControlStep.step`; its result goes out as ``AXLE_CMD`` and
``TV_STATUS``, stamped with the step. ``MODE`` feeds the step's mode queue (a ModeState stamped
``s`` applies from the first step after ``s``; none for ``mode_timeout`` counts as MODE_SAFE).
Both rules are what the embedded graph's FIFO order gives, so a multi-process ROS 2 run computes
what the embedded run computes.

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
from eaxle_runtime.messages import AxleState, DriverInput, ModeState, VehicleState
from eaxle_runtime.sync import ExactTime, stamp_ns
from eaxle_tv.step import AllocatorConfig, ControlStep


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
        MODE.subscribe(host, self.on_mode)
        ExactTime(host, AXLE_STATE, (VEHICLE_STATE, DRIVER_INPUT), self.on_step)

    def on_mode(self, msg: ModeState) -> None:
        """The supervisor's mode and active clutch, in force from the next step on."""
        self.control.mode_received(stamp_ns(msg), Mode(msg.mode), Clutch(msg.active_clutch))

    def on_step(self, axle: AxleState, vehicle: VehicleState | None, driver: DriverInput | None) -> None:
        """One control step, stamped with the plant's step."""
        now = stamp_ns(axle)
        t_sum = driver.torque_request if driver else 0.0
        r = self.control.step(
            now, steer=driver.steer_angle if driver else 0.0, t_sum=t_sum,
            v_x=vehicle.vx if vehicle else 0.0, yaw_rate=vehicle.yaw_rate if vehicle else 0.0,
            omega_m_left=axle.motor_speed_left, omega_m_right=axle.motor_speed_right,
            slip_c1=axle.clutch_slip_speed_c1, slip_c2=axle.clutch_slip_speed_c2,
            a_x=vehicle.ax if vehicle else 0.0,
            wheel_left=axle.wheel_speed_left, wheel_right=axle.wheel_speed_right,
            shaft_left=axle.shaft_torque_left, shaft_right=axle.shaft_torque_right,
            normal_force_c1=axle.clutch_normal_force_c1, normal_force_c2=axle.clutch_normal_force_c2,
            locked_c1=axle.clutch_locked_c1, locked_c2=axle.clutch_locked_c2,
        )  # fmt: skip
        a, cc, tv = r.allocation, r.clutch, r.tv
        header = self.host.types.header(now)
        self.pub_cmd.publish(self.pub_cmd.msg_type(
            header=header, mode=int(r.mode), motor_torque_left=a.t_m_left, motor_torque_right=a.t_m_right,
            clutch_torque_c1=a.t_c1, clutch_torque_c2=a.t_c2, clutch_normal_force_c1=cc.normal_force_c1,
            clutch_normal_force_c2=cc.normal_force_c2, clutch_lock_c1=cc.lock_c1, clutch_lock_c2=cc.lock_c2,
            t_sum_request=t_sum, delta_tw_request=tv.delta_tw_request,
        ))  # fmt: skip
        self.pub_status.publish(self.pub_status.msg_type(
            header=header, yaw_rate_ref=tv.yaw_rate_ref, yaw_rate_ref_linear=tv.yaw_rate_ref_linear,
            yaw_rate_error=tv.yaw_rate_error, delta_tw_request=tv.delta_tw_request, delta_tw_allocated=a.delta_tw,
            delta_tw_max_mode1=r.delta_tw_max_mode1, delta_tw_max_mode2a=r.delta_tw_max_mode2a, t_sum=t_sum,
            t_sum_allocated=a.t_sum, saturated=a.saturated, solve_time=r.solve_time,
        ))  # fmt: skip

    def close(self) -> None:
        """Nothing to release."""
