"""Every topic and service of the eaxle graph, declared once: name, type, QoS, nominal rate, publisher.

Nodes advertise and subscribe through these declarations (``AXLE_CMD.advertise(host)``,
``AXLE_STATE.subscribe(host, self.on_state)``); the recorder's callers, ``eaxle graph``, the ROS
launcher, the analysis and the README's topic table (:func:`markdown_table`, a test keeps them
equal) take names and types from here. A topic or type string literal anywhere else is a bug.

Rates are nominal, at the shipped parameters (``sim.rate_hz`` = 1 kHz, the supervisor's
``rate_hz`` = 100 Hz, the DBC's cycle times); 0 means "on events".
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, ClassVar, Generic, Protocol, TypeVar

from eaxle_runtime.host import RELIABLE, Client, Host, Newest, Publisher, Qos
from eaxle_runtime.messages import (
    AxleCommand,
    AxleState,
    Clock,
    DiagnosticArray,
    DriverInput,
    Frame,
    ModeState,
    SetMode,
    TvStatus,
    VehicleState,
)


class Message(Protocol):
    """A typed message class (:mod:`eaxle_runtime.messages`)."""

    __msgtype__: ClassVar[str]


M = TypeVar("M", bound=Message)


@dataclasses.dataclass(frozen=True)
class TopicSpec(Generic[M]):
    """One topic: its name, message class, publishing node(s), nominal rate and offered QoS."""

    name: str
    type: type[M]
    publishers: tuple[str, ...]
    rate_hz: float  # nominal messages per second at the shipped parameters; 0: on events
    description: str
    qos: Qos = RELIABLE

    @property
    def typename(self) -> str:
        """The ROS type, ``pkg/msg/Name``."""
        return self.type.__msgtype__

    def advertise(self, host: Host) -> Publisher[M]:
        """``host.create_publisher`` for this topic."""
        return host.create_publisher(self.type, self.name, self.qos)

    def subscribe(self, host: Host, callback: Callable[[M], None]) -> None:
        """``host.create_subscription`` for this topic."""
        host.create_subscription(self.type, self.name, callback, self.qos)

    def hold(self, host: Host) -> Newest[M]:
        """``host.hold_newest`` for this topic."""
        return host.hold_newest(self.type, self.name, self.qos)


@dataclasses.dataclass(frozen=True)
class ServiceSpec:
    """One service: its name, service class and serving node."""

    name: str
    type: type[Any]
    server: str
    description: str

    @property
    def typename(self) -> str:
        """The ROS type, ``pkg/srv/Name``."""
        return str(self.type.__srvtype__)

    def serve(self, host: Host, callback: Callable[[Any, Any], Any]) -> None:
        """``host.create_service`` for this service."""
        host.create_service(self.type, self.name, callback)

    def client(self, host: Host) -> Client:
        """``host.create_client`` for this service."""
        return host.create_client(self.type, self.name)


VEHICLE_STATE = TopicSpec(
    "/eaxle/vehicle_state", VehicleState, ("sim",), 1000.0, "planar vehicle state, per-wheel tire quantities"
)
DRIVER_INPUT = TopicSpec("/eaxle/driver_input", DriverInput, ("sim",), 1000.0, "the driver model's δ_f and T_Σ*")
AXLE_STATE = TopicSpec(
    "/eaxle/axle_state", AxleState, ("sim",), 1000.0, "realized axle state; published last of the plant's step"
)
AXLE_CMD = TopicSpec(
    "/eaxle/axle_cmd", AxleCommand, ("allocator",), 1000.0, "motor torques, clutch forces and locks, one per step"
)
TV_STATUS = TopicSpec("/eaxle/tv_status", TvStatus, ("allocator",), 1000.0, "yaw reference, PI and allocation status")
MODE = TopicSpec("/eaxle/mode", ModeState, ("supervisor",), 100.0, "the supervisor's mode, clutch and fault")
DIAGNOSTICS = TopicSpec(
    "/diagnostics", DiagnosticArray, ("supervisor", "bridge"), 11.0, "supervisor 1 Hz and on changes, bridge 10 Hz"
)
CAN_TX = TopicSpec("/eaxle/can/tx", Frame, ("bridge",), 2300.0, "every frame the bridge sends (DBC cycle times)")
CAN_RX = TopicSpec("/eaxle/can/rx", Frame, ("bridge",), 0.0, "every frame the bridge hears, its own echoes excepted")
CAN_FEEDBACK = TopicSpec(
    "/eaxle/can/feedback", AxleState, ("bridge",), 0.0, "the bus's actual values as AxleState (NaN: not on the bus)"
)
ECU_AXLE_CMD = TopicSpec(
    "/eaxle/ecu/axle_cmd", AxleCommand, ("ecu",), 1000.0, "what the emulated ECUs realize (the plant's input via CAN)"
)
CLOCK = TopicSpec("/clock", Clock, ("sim",), 1000.0, "simulated time under ROS 2 (the clock source)", Qos(depth=1))

SET_MODE = ServiceSpec("/eaxle/set_mode", SetMode, "supervisor", "force a mode (or MODE_AUTO: release it)")

#: Every topic, in the order the README lists them.
TOPICS: tuple[TopicSpec[Any], ...] = (
    VEHICLE_STATE, DRIVER_INPUT, AXLE_STATE, AXLE_CMD, TV_STATUS, MODE, DIAGNOSTICS,
    CAN_TX, CAN_RX, CAN_FEEDBACK, ECU_AXLE_CMD, CLOCK,
)  # fmt: skip
SERVICES: tuple[ServiceSpec, ...] = (SET_MODE,)


def topic(name: str) -> TopicSpec[Any]:
    """The declaration of topic ``name``."""
    for spec in TOPICS:
        if spec.name == name:
            return spec
    raise KeyError(f"no topic {name!r} is declared; declared: {', '.join(t.name for t in TOPICS)}")


def _qos_text(q: Qos) -> str:
    return f"{q.reliability}/{q.durability}/{q.depth}"


def markdown_table() -> str:
    """The README's table of topics and services (a test holds the README to it)."""
    lines = ["| topic | type | publisher | rate | QoS | what |", "| --- | --- | --- | --- | --- | --- |"]
    for t in TOPICS:
        rate = f"{t.rate_hz:g} Hz" if t.rate_hz else "events"
        who = ", ".join(t.publishers)
        lines.append(f"| `{t.name}` | `{t.typename}` | {who} | {rate} | {_qos_text(t.qos)} | {t.description} |")
    for s in SERVICES:
        lines.append(f"| `{s.name}` | `{s.typename}` (service) | {s.server} | on request | - | {s.description} |")
    return "\n".join(lines)
