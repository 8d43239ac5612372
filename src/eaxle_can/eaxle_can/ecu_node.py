"""The ECU emulator node ``ecu``: the inverters and the clutch actuator on the graph's bus.

Wraps :class:`~eaxle_can.emulator.EcuEmulator`: reads the bridge's setpoint frames from the bus,
answers with actual-value and status frames built from the plant's ``AXLE_STATE``, and publishes
what the ECUs realize as eaxle_msgs/AxleCommand on ``ECU_AXLE_CMD`` every poll, so that a plant
subscribed there (``AXLE_CMD`` remapped to it) closes the loop through the codec:
allocator → bridge → bus → ECUs → plant. Fields the bus does not carry (``clutch_torque_*``,
``t_sum_request``, ``delta_tw_request``) are NaN.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import ClassVar

from eaxle_can.bus import BusParams, Port
from eaxle_can.dbc import load_bus
from eaxle_can.emulator import EcuEmulator, EmulatorConfig
from eaxle_model.axle import PREFIX, AxleParams, default_file
from eaxle_params.schema import schema, spec
from eaxle_runtime.host import Host, package_file
from eaxle_runtime.interface import AXLE_STATE, ECU_AXLE_CMD
from eaxle_runtime.messages import AxleState

POLL_LIMIT = 1000


@schema
class EcuParams:
    """What the emulated hardware reports beyond the plant state."""

    stroke_at_max_force: float = spec("m", "ball-ramp stroke at F_N,max (stroke linear in F_N)", 1.0e-4, 0.05)
    motor_temperature: float = spec("degC", "reported motor temperature", -40.0, 250.0)
    inverter_temperature: float = spec("degC", "reported inverter temperature", -40.0, 150.0)
    clutch_temperature: float = spec("degC", "reported clutch-actuator temperature", -40.0, 215.0)


class EcuNode:
    """Plays INV_L, INV_R and CLUTCH_ACT of the DBC on a python-can bus."""

    NAME: ClassVar[str] = "ecu"
    DEFAULTS: ClassVar[tuple[Path, ...]] = (default_file(), package_file("eaxle_can", "config/ecu.yaml"))

    def __init__(self, host: Host) -> None:
        self.host = host
        axle = host.parameters(AxleParams, PREFIX)
        self.p = host.parameters(EcuParams)
        bus_params = host.parameters(BusParams)
        self.port = Port(bus_params)
        if self.port.bus is None:
            raise ValueError("the ecu node needs a bus: set its 'interface' to a python-can interface")
        config = EmulatorConfig(
            normal_force_max=axle.clutch.normal_force_max,
            stroke_at_max_force=self.p.stroke_at_max_force,
            motor_temperature=self.p.motor_temperature,
            inverter_temperature=self.p.inverter_temperature,
            clutch_temperature=self.p.clutch_temperature,
        )
        self.emulator = EcuEmulator(load_bus(bus_params.dbc or None), config, start_ns=host.now_ns())
        self.plant = AxleState()
        self.pub = ECU_AXLE_CMD.advertise(host)
        AXLE_STATE.subscribe(host, self.on_state)
        for frame in self.emulator.frames():
            host.create_timer(frame.cycle_time, self._sender(frame.name, frame.frame_id))
        host.create_timer(bus_params.poll_period, self.poll)

    def on_state(self, msg: AxleState) -> None:
        """Take the plant values the ECUs report."""
        self.plant = msg

    def _sender(self, name: str, frame_id: int) -> Callable[[], None]:
        def send() -> None:
            self.port.send(frame_id, self.emulator.payload(name, self.plant, self.host.now_ns()))

        return send

    def poll(self) -> None:
        """Take the setpoints on the bus and publish what the ECUs realize."""
        now = self.host.now_ns()
        for msg in self.port.drain(POLL_LIMIT):
            self.emulator.hear(msg, now)
        realized = self.emulator.command(now)
        self.pub.publish(self.pub.msg_type(
            header=self.host.types.header(now), mode=self.emulator.mode(now).mode,
            motor_torque_left=realized.motor_torque_left, motor_torque_right=realized.motor_torque_right,
            clutch_torque_c1=math.nan, clutch_torque_c2=math.nan,
            clutch_normal_force_c1=realized.clutch_normal_force_c1,
            clutch_normal_force_c2=realized.clutch_normal_force_c2,
            clutch_lock_c1=realized.clutch_lock_c1, clutch_lock_c2=realized.clutch_lock_c2,
            t_sum_request=math.nan, delta_tw_request=math.nan,
        ))  # fmt: skip

    def close(self) -> None:
        """Shut the bus down."""
        self.port.close()
