"""The CAN bridge node ``bridge``: AxleCommand → setpoint frames, feedback frames → topics.

Sends the DBC's VCU frames (motor setpoints left/right, clutch setpoints, the supervisor mode) at
their cycle times on a python-can bus and mirrors each as can_msgs/Frame on ``CAN_TX`` (while the
topic has a subscriber: a recorder, a live view, another node; a frame nobody takes is not built); reads the
bus every ``poll_period``, mirrors what it hears (its own echoes excepted) on ``CAN_RX``, checks
and decodes it (:class:`~eaxle_can.receiver.Receiver`) and publishes the measured values as
eaxle_msgs/AxleState on ``CAN_FEEDBACK`` (fields not carried on the bus are NaN), and its health on
``/diagnostics`` (:mod:`eaxle_can.health`). Without a fresh AxleCommand (``command_timeout``) it
sends safe setpoints: inverters disabled at zero torque, clutches open. A VCU frame of the DBC that
the bridge has no builder for is refused when the node starts.

``ros2 run eaxle_can bridge --ros-args -p interface:=socketcan -p channel:=vcan0``
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import can
import numpy as np

from eaxle_can.bus import BusParams, Port
from eaxle_can.dbc import BRIDGE_NODE, DbcError, load_bus
from eaxle_can.feedback import CLUTCH_STATUS, axle_feedback
from eaxle_can.health import HARDWARE_ID, bus_status, ecu_statuses, frame_statuses
from eaxle_can.receiver import UNREPRESENTABLE, Receiver, Reject
from eaxle_can.sendplan import (
    COMMAND_ARG,
    FRAME_FIELDS,
    MODE_ARG,
    Builder,
    Outputs,
    Planned,
    Slot,
    compile_slot,
    plan,
)
from eaxle_can.setpoints import (
    CLUTCH_EXPRESSIONS,
    CLUTCH_INPUTS,
    CLUTCH_SETPOINTS,
    MODE_EXPRESSIONS,
    MODE_INPUTS,
    MOTOR_EXPRESSIONS,
    MOTOR_SETPOINTS,
    SAFE,
    ModeBroadcast,
)
from eaxle_can.setpoints import MODE as MODE_FRAME
from eaxle_can.transmitter import Transmitter
from eaxle_model.axle import PREFIX, AxleParams, default_file
from eaxle_params.schema import schema, spec
from eaxle_runtime.backend import MessageBackend
from eaxle_runtime.diagnostics import Diagnostics, Status
from eaxle_runtime.host import Host, package_file
from eaxle_runtime.interface import AXLE_CMD, CAN_FEEDBACK, CAN_RX, CAN_TX, MODE
from eaxle_runtime.messages import AxleCommand, AxleState, Frame, ModeState

#: can_msgs/Frame's data type (a dtype object: cheaper per frame than the scalar type).
UINT8 = np.dtype(np.uint8)
#: Most frames read from the bus in one poll (a flooding bus cannot starve the node's other timers).
POLL_LIMIT = 1000
#: Most calls one send timer's schedule spans (the least common multiple of its frames' cycles).
MAX_SCHEDULE = 1000
E = TypeVar("E")
#: What each call of a send timer sends: call n the frames of ``schedule[n % len(schedule)]``.
Schedule = tuple[tuple[E, ...], ...]


@schema
class BridgeParams:
    """The bridge's own parameters (the bus ones are :class:`~eaxle_can.bus.BusParams`)."""

    command_timeout: float = spec("s", "safe setpoints when no AxleCommand arrived for this long", 1.0e-3, 10.0)
    diagnostics_period: float = spec("s", "period of /diagnostics", 0.01, 10.0)


class BridgeNode:
    """AxleCommand and ModeState to the bus; the bus to /eaxle/can/rx, /eaxle/can/feedback, /diagnostics."""

    NAME: ClassVar[str] = "bridge"
    DEFAULTS: ClassVar[tuple[Path, ...]] = (default_file(), package_file("eaxle_can", "config/bridge.yaml"))

    def __init__(self, host: Host) -> None:
        self.host = host
        self.axle = host.parameters(AxleParams, PREFIX)
        self.p = host.parameters(BridgeParams)
        bus_params = host.parameters(BusParams)
        spec_ = load_bus(bus_params.dbc or None)
        self.port = Port(bus_params)
        self.tx = Transmitter(spec_, [BRIDGE_NODE])
        self.rx = Receiver(spec_, [BRIDGE_NODE], start_ns=host.now_ns()) if self.port.bus is not None else None
        self.fault_labels = spec_.frame(CLUTCH_STATUS["c1"]).signal("FaultCode").choices
        self.command: AxleCommand | None = None  # the latest, a value (its actuator fields are the setpoints)
        self.command_ns = 0
        self.safe = True
        self.mode = ModeBroadcast()
        self.latest: dict[str, dict[str, float]] = {}
        self._feedback_template = not_measured()
        self._header = host.types.header  # the frames of one instant share their header
        self.pub_tx = CAN_TX.advertise(host)
        self.pub_rx = CAN_RX.advertise(host)
        self._frame = host.types.stamped(Frame, FRAME_FIELDS)
        self._data = frame_data(host.types)
        self.pub_feedback = CAN_FEEDBACK.advertise(host)
        self.diagnostics = Diagnostics(host, HARDWARE_ID)
        AXLE_CMD.subscribe(host, self.on_command)
        MODE.subscribe(host, self.on_mode)
        builders = self.builders()
        entries: list[tuple[int, Planned]] = []  # (cycle time in ns, frame), in DBC order
        for frame in self.tx.frames():
            if frame.name not in builders:
                raise DbcError(
                    f"{bus_params.dbc or 'eaxle.dbc'}: {BRIDGE_NODE} frame {frame.name} has no builder in the bridge "
                    f"(it builds {', '.join(builders)})"
                )
            entries.append((round(frame.cycle_time * 1e9), plan(frame, builders[frame.name])))
        for period_ns, schedule in schedules(entries):
            host.create_timer(period_ns / 1e9, self._sender(schedule))
        if self.rx is not None:
            host.create_timer(bus_params.poll_period, self.poll)
        host.create_timer(self.p.diagnostics_period, self.publish_diagnostics)

    def builders(self) -> dict[str, Builder]:
        """Every frame the bridge sends, by DBC frame name: what its signals carry, with and without a fresh command.

        The expressions of :mod:`eaxle_can.setpoints`, their inputs bound to the fresh AxleCommand's
        fields (``command``) or, without one, to the safe setpoints; the mode broadcast to the
        supervisor's latest decision (``mode``) in both.
        """
        limit = self.axle.motor.t_max

        def motor(side: str) -> Builder:
            torque = f"motor_torque_{side}"
            return Builder(
                MOTOR_EXPRESSIONS,
                {"torque": f"{COMMAND_ARG}.{torque}", "torque_limit": limit, "enabled": True},
                {"torque": getattr(SAFE, torque), "torque_limit": limit, "enabled": SAFE.motors_enabled},
            )

        mode = {name: f"{MODE_ARG}.{name}" for name in MODE_INPUTS}
        return {
            MOTOR_SETPOINTS["left"]: motor("left"),
            MOTOR_SETPOINTS["right"]: motor("right"),
            CLUTCH_SETPOINTS: Builder(
                CLUTCH_EXPRESSIONS,
                {name: f"{COMMAND_ARG}.clutch_{name}" for name in CLUTCH_INPUTS},
                {name: getattr(SAFE, f"clutch_{name}") for name in CLUTCH_INPUTS},
            ),
            MODE_FRAME: Builder(MODE_EXPRESSIONS, mode, mode),
        }

    # ---- inputs -------------------------------------------------------------------------------
    def on_command(self, msg: AxleCommand) -> None:
        """Take an AxleCommand (its actuator part is what the setpoint frames carry)."""
        self.command = msg
        self.command_ns = self.host.now_ns()

    def on_mode(self, msg: ModeState) -> None:
        """Take the supervisor's decision for the mode broadcast."""
        self.mode = ModeBroadcast(
            mode=msg.mode,
            active_clutch=msg.active_clutch,
            clutch_state=msg.clutch_state,
            fault=msg.fault,
            forced=bool(msg.forced),
        )

    def _safe_setpoints(self, safe: bool) -> None:
        """Switch to the safe setpoints (no fresh AxleCommand: warned) or back to the commanded ones."""
        if safe:
            self.host.logger.warning(f"no AxleCommand for {self.p.command_timeout:g} s: sending safe setpoints")
        self.safe = safe

    # ---- bus ----------------------------------------------------------------------------------
    def _sender(self, schedule: Schedule[Planned]) -> Callable[[], None]:
        """The timer callback sending the frames due in order, mirrored while subscribed.

        Its n-th call sends ``schedule[n % len(schedule)]``, with the latest AxleCommand while it is
        fresh (``command_timeout``), else the safe setpoints. Without a bus and without a subscriber
        the payloads go nowhere and are not built: each frame's values are still clamped and counted
        and its E2E counter steps on, so that the diagnostics and every frame built later are what
        they would have been. Each call's frames are generated functions (:mod:`eaxle_can.sendplan`),
        compiled once per distinct set of frames.
        """
        now_ns, subscribed, header = self.host.now_ns, self.pub_tx.get_subscription_count, self._header
        port_send = self.port.send if self.port.bus is not None else None  # no bus: nothing to send to
        typed = Frame if self.host.types.of(Frame) is Frame else None  # the embedded graph's: built in place
        out = Outputs(port_send, self.pub_tx.publish, self._frame, self._data, typed)
        compiled: dict[tuple[str, ...], Slot] = {}
        for frames in schedule:
            key = tuple(f.name for f in frames)
            if key not in compiled:
                compiled[key] = compile_slot(self.tx, frames, out)
        # plain tuples: unpacking one is quicker than unpacking a named tuple
        slots = tuple((s.skip, s.bus, s.mirror) for s in (compiled[tuple(f.name for f in fs)] for fs in schedule))
        length = len(slots)
        timeout = self.p.command_timeout * 1e9
        calls = 0

        def send() -> None:
            nonlocal calls
            calls += 1
            skip, bus, mirror = slots[calls % length]
            now = now_ns()
            command = self.command if now - self.command_ns <= timeout else None  # None: none yet, or stale
            if (command is None) is not self.safe:
                self._safe_setpoints(command is None)
            if subscribed() > 0:  # can_msgs/Frame only for a subscriber or the recorder
                mirror(command, self.mode, header(now))
            elif bus is not None:
                bus(command, self.mode)
            else:
                skip(command, self.mode)

        return send

    def poll(self) -> None:
        """Read the bus: check, decode, mirror; publish the feedback when a frame was taken."""
        assert self.rx is not None
        now = self.host.now_ns()
        taken = False
        for msg in self.port.drain(POLL_LIMIT):
            got, reject = self.rx.hear(msg, now)
            # its own frames are on CAN_TX; what can_msgs/Frame cannot hold is only counted
            if reject is not Reject.ECHO and reject not in UNREPRESENTABLE:
                self.pub_rx.publish(self._heard_frame(now, msg))
            if got is not None:
                self.latest[got.spec.name] = dict(zip((s.name for s in got.spec.data_signals), got.values, strict=True))
                taken = True
        self.rx.check_timeouts(now)
        if taken:
            self.publish_feedback()

    def current(self) -> dict[str, Mapping[str, float] | None]:
        """The latest accepted feedback by frame name, None where timed out."""
        if self.rx is None:
            return {}
        return {name: None if h.timed_out else self.latest.get(name) for name, h in self.rx.health.items()}

    # ---- outputs ------------------------------------------------------------------------------
    def _heard_frame(self, now: int, heard: can.Message) -> Frame:
        """can_msgs/Frame of a frame heard on the bus (one it can hold: a CAN ID, at most 8 data bytes)."""
        data = bytes(heard.data)
        padded = data.ljust(8, b"\0")
        remote = bool(heard.is_remote_frame)
        return self._frame(
            self._header(now),
            (
                heard.arbitration_id,
                remote,
                bool(heard.is_extended_id),
                bool(heard.is_error_frame),
                heard.dlc if remote else len(data),
                padded if self._data is None else self._data(padded),
            ),
        )

    def publish_feedback(self) -> None:
        """The measured axle state as AxleState on /eaxle/can/feedback."""
        values = {**self._feedback_template, **axle_feedback(self.current()), "mode": self.mode.mode}
        header = self.host.types.header(self.host.now_ns())
        self.pub_feedback.publish(self.pub_feedback.msg_type(header=header, **values))

    def statuses(self) -> list[Status]:
        """The bridge's diagnostic statuses now."""
        out = [bus_status(self.port.where, self.port.state, self.port.counters(), self.safe, self.rx, self.tx.clamped)]
        if self.rx is not None:
            self.rx.check_timeouts(self.host.now_ns())
            out += frame_statuses(self.rx, self.host.now_ns())
            out += ecu_statuses(self.current(), self.fault_labels)
        return out

    def publish_diagnostics(self) -> None:
        """Every status as one DiagnosticArray on /diagnostics."""
        self.diagnostics.publish(self.statuses())

    def close(self) -> None:
        """Shut the bus down."""
        self.port.close()


def schedules(entries: Sequence[tuple[int, E]]) -> list[tuple[int, Schedule[E]]]:
    """The send timers of frames with cycle times in ns, in DBC order: (period in ns, what each call sends).

    One timer at the shortest cycle time sends every frame whose cycle time is a multiple of it, each
    frame at the calls its cycle divides, in DBC order (while the schedule stays within
    :data:`MAX_SCHEDULE` calls); any other frame has a timer of its own. Each timer sends its frames of
    an instant in DBC order, at their cycle times from the start (the shared timer's before the others').
    """
    base = min((cycle for cycle, _ in entries), default=0)
    shared: list[tuple[int, E]] = []
    alone: list[tuple[int, Schedule[E]]] = []
    length = 1
    for cycle, entry in entries:
        if cycle % base == 0 and math.lcm(length, cycle // base) <= MAX_SCHEDULE:
            length = math.lcm(length, cycle // base)
            shared.append((cycle // base, entry))
        else:
            alone.append((cycle, ((entry,),)))
    schedule = tuple(tuple(e for every, e in shared if n % every == 0) for n in range(length))
    return [(base, schedule), *alone] if shared else alone


def frame_data(types: MessageBackend) -> Callable[[bytes], Any] | None:
    """can_msgs/Frame's ``data`` of 8 bytes in ``types``' classes: None where it is the bytes themselves.

    The typed classes (the embedded graph) hold the bytes as they are: what their CDR serializer
    packs (``uint8[8]`` from any 8-byte bytes-like, as a numpy array would be) and what the graph's
    subscribers read, at a third of a frame's cost less than a numpy array each. rosidl's class
    wants a ``numpy.uint8`` array (or a sequence of ints).
    """
    if types.of(Frame) is Frame:
        return None
    return lambda data: np.frombuffer(data, UINT8)


def not_measured() -> dict[str, Any]:
    """AxleState fields (header excepted) with NaN for every float the bus does not carry."""
    blank = AxleState()
    return {
        f.name: math.nan if isinstance(getattr(blank, f.name), float) else getattr(blank, f.name)
        for f in dataclasses.fields(AxleState)
        if f.name != "header"
    }
