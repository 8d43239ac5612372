"""The ``sim`` node: the plant and the driver model of one scenario, the run's clock.

Every 1/rate_hz it steps the plant under the held actuator inputs and publishes, in this order,
``VEHICLE_STATE``, ``DRIVER_INPUT`` and ``AXLE_STATE`` (:mod:`eaxle_runtime.interface`), all
stamped with the step's time, so a controller triggered by AxleState already holds the same step's
vehicle state and driver request. It consumes ``AXLE_CMD`` (motor torques, clutch normal forces
and lock requests) and ``MODE``. Before the first command, when the last one is older than
``command_timeout`` and while the supervisor reports MODE_SAFE, the inputs are zero torque and open
clutches (:mod:`eaxle_plant.commands`). At the scenario's duration or stop condition it asks the
host to end the run.

``ros2 run eaxle_plant sim --ros-args --params-file SCENARIO.yaml`` (the rclpy host publishes
``/clock`` from this node's simulated time).
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from eaxle_model.axle import AxleParams, default_file
from eaxle_plant.commands import CommandHold, actuators
from eaxle_plant.driver import Driver, DriverOutput
from eaxle_plant.plant import AXLE_STATE_FIELDS, VEHICLE_STATE_FIELDS, Plant
from eaxle_plant.scenario import stop_reason
from eaxle_plant.simparams import NODE, SimParams
from eaxle_plant.simparams import default_file as sim_defaults
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE, DRIVER_INPUT, MODE, VEHICLE_STATE
from eaxle_runtime.messages import AxleCommand, AxleState, DriverInput, ModeState, VehicleState


class SimNode:
    """Plant + driver on a timer; AxleCommand and ModeState in (module docstring)."""

    NAME: ClassVar[str] = NODE
    DEFAULTS: ClassVar[tuple[Path, ...]] = (default_file(), sim_defaults())

    def __init__(self, host: Host) -> None:
        self.host = host
        axle = host.parameters(AxleParams, prefix="axle")
        p = self.params = host.parameters(SimParams)
        self.plant = Plant(axle, p)
        self.driver = Driver(p.driver, p.scenario, p.vehicle)
        self.hold = CommandHold(round(p.command_timeout * 1e9))
        self.request = self.driver.values(0.0, self.plant.vx, 0.0)  # DriverOutput's fields
        self.pub_vehicle = VEHICLE_STATE.advertise(host)
        self.pub_driver = DRIVER_INPUT.advertise(host)
        self.pub_axle = AXLE_STATE.advertise(host)
        self.vehicle_state = host.types.stamped(VehicleState, VEHICLE_STATE_FIELDS)  # from the plant's named outputs
        self.axle_state = host.types.stamped(AxleState, AXLE_STATE_FIELDS)
        self.driver_input = host.types.stamped(DriverInput, DriverOutput._fields)
        self.header = host.types.header  # the messages of one step share their header
        AXLE_CMD.subscribe(host, self.on_command)
        MODE.subscribe(host, self.on_mode)
        host.create_timer(1.0 / p.rate_hz, self.on_tick)

    def on_command(self, msg: AxleCommand) -> None:
        """Hold the allocator's actuator commands."""
        self.hold.command(self.host.now_ns(), msg)

    def on_mode(self, msg: ModeState) -> None:
        """The supervisor's mode (MODE_SAFE holds the inputs safe)."""
        self.hold.mode(int(msg.mode))

    def on_tick(self) -> None:
        """One plant step, then the step's messages, then the stop check."""
        now = self.host.now_ns()
        cmd, safe = self.hold.inputs(now)
        self.plant.step(*actuators(cmd), self.request[0])  # the last request's δ_f
        t = now * 1e-9
        vx = self.plant.vx
        self.request = request = self.driver.values(t, vx, self.plant.dt)
        axle, vehicle = self.plant.message_values(safe)
        header = self.header(now)
        self.pub_vehicle.publish(self.vehicle_state(header, vehicle))
        self.pub_driver.publish(self.driver_input(header, request))
        self.pub_axle.publish(self.axle_state(header, axle))
        reason = stop_reason(self.params.scenario, t, vx)
        if reason is not None:
            self.host.request_stop(reason)

    def close(self) -> None:
        """Nothing to release."""
