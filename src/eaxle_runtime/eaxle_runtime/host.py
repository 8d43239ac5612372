"""The host interface every node of the graph is written against, and what every host shares.

A node is a plain class constructed with a :class:`Host`. It may use only what this module
declares: typed parameters, publishers, subscriptions, timers, a service server and client, the
run's clock, a logger and a stop request. The calls take rclpy's argument order, so a node reads
like an rclpy node. The embedded lockstep graph (:mod:`eaxle_runtime.graph`) and the rclpy host
(:mod:`eaxle_runtime.ros_host`) implement it; :class:`HostBase` holds what they share (parameter
declaration from the resolved values, the unconsumed-parameter check), as python-can's ``BusABC``
holds what every bus shares. A node class looks like::

    class Allocator:
        NAME = "allocator"                       # default node name
        DEFAULTS = (axle_defaults(), package_file("eaxle_tv", "config/allocator.yaml"))

        def __init__(self, host: Host) -> None:
            self.p = host.parameters(AllocatorParams)
            self.pub = host.create_publisher(AxleCommand, AXLE_CMD.name, AXLE_CMD.qos)
            host.create_subscription(AxleState, AXLE_STATE.name, self.on_state, AXLE_STATE.qos)

        def on_state(self, msg: AxleState) -> None:
            self.pub.publish(self.pub.msg_type(header=msg.header, mode=...))

        def close(self) -> None: ...

Message classes are the typed ones of :mod:`eaxle_runtime.messages`; a publisher's ``msg_type``
is the class this host publishes (the rosidl class under ROS, with the same fields), and
:attr:`Host.types` gives the others (headers, nested types). Topics come declared from
:mod:`eaxle_runtime.interface` (``AXLE_CMD.advertise(host)`` is the call above).
"""

from __future__ import annotations

import abc
import dataclasses
from collections.abc import Callable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any, ClassVar, Generic, Literal, Protocol, TypeVar

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError, Spec, build, specs
from eaxle_runtime.backend import MessageBackend

T = TypeVar("T")
M = TypeVar("M")

Reliability = Literal["reliable", "best_effort"]
Durability = Literal["volatile", "transient_local"]


@dataclasses.dataclass(frozen=True)
class Qos:
    """The QoS a publisher offers or a subscription requests (history is always keep-last)."""

    depth: int = 100
    reliability: Reliability = "reliable"
    durability: Durability = "volatile"


#: Default QoS: reliable, volatile, keep the last 100 (100 ms of the plant's 1 kHz topics, so a
#: reader that falls behind for a moment, such as ros2 bag record, loses nothing).
RELIABLE = Qos()
#: Latched: late subscribers get the last message (parameters, mode announcements).
LATCHED = Qos(depth=1, durability="transient_local")
#: Sensor-style: best effort, depth 1.
BEST_EFFORT = Qos(depth=1, reliability="best_effort")


class Publisher(Protocol, Generic[M]):
    """Publishes messages of one type on one topic (rclpy's ``Publisher``, with its subscription count)."""

    @property
    def msg_type(self) -> type[M]:
        """The class this host's messages of the topic are (build them with it)."""

    def publish(self, msg: M) -> None:
        """Send ``msg`` to every subscriber (and the recorder)."""

    def get_subscription_count(self) -> int:
        """How many subscriptions (a recorder's and a live view's among them) the topic has now.

        A node may skip building a message nobody takes, as rclpy nodes do (the bridge's CAN mirror).
        """


class Newest(Generic[M]):
    """The newest message of one topic and when it arrived on the host's clock (both None before the first)."""

    __slots__ = ("message", "received")

    def __init__(self) -> None:
        self.message: M | None = None
        self.received: int | None = None


class Timer(Protocol):
    """A periodic callback on the run's clock."""

    def cancel(self) -> None:
        """Stop the timer."""


class Client(Protocol):
    """A service client. Responses arrive through the callback (synchronously in the embedded graph)."""

    def call_async(self, request: Any, on_response: Callable[[Any], None]) -> None:
        """Send ``request``; ``on_response(response)`` runs when the answer arrives."""


class Logger(Protocol):
    """Node logger (rclpy's severities)."""

    def debug(self, msg: str) -> None: ...
    def info(self, msg: str) -> None: ...
    def warning(self, msg: str) -> None: ...
    def error(self, msg: str) -> None: ...


class Host(Protocol):
    """What a node may use. Topic and service names are remappable by the host."""

    @property
    def name(self) -> str:
        """This node's name."""

    @property
    def types(self) -> MessageBackend:
        """This host's message classes for the typed ones (headers, nested types, backend details)."""

    @property
    def logger(self) -> Logger:
        """This node's logger."""

    def parameters(self, schema: type[T], prefix: str = "") -> T:
        """Declare every parameter of ``schema`` (under ``prefix.``) and return their values.

        Values come from the node class's ``DEFAULTS`` files, then the run's parameter files, then
        overrides; a missing, unknown or out-of-range value raises ``ParameterError`` naming the
        file, the key and the allowed range.
        """

    def create_publisher(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Publisher[M]:
        """A publisher of ``msg_type`` (a class of :mod:`eaxle_runtime.messages`) on ``topic``."""

    def create_subscription(
        self, msg_type: type[M], topic: str, callback: Callable[[M], None], qos: Qos = RELIABLE
    ) -> None:
        """Call ``callback(msg)`` for every message on ``topic``."""

    def hold_newest(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Newest[M]:
        """The newest message on ``topic`` and its arrival time, kept current: a sample-and-hold reader.

        A subscription whose callback keeps the message (rclpy); the embedded graph keeps it
        without a callback. A periodic node reads it in its timer.
        """

    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer:
        """Call ``callback()`` every ``period`` seconds of the run's clock, first at ``now + period``."""

    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None:
        """Serve ``srv_type`` (e.g. ``SetMode``): ``callback(request, response)`` fills and returns the response."""

    def create_client(self, srv_type: type[Any], name: str) -> Client:
        """A client of the service ``name``."""

    def now_ns(self) -> int:
        """The run's clock (simulated time), nanoseconds."""

    def request_stop(self, reason: str) -> None:
        """Ask the host to end the run after the current step (a scenario's stop condition)."""


class NodeClass(Protocol):
    """What a host needs from a node class."""

    NAME: ClassVar[str]
    DEFAULTS: ClassVar[tuple[Path, ...]]

    def __init__(self, host: Host) -> None: ...

    def close(self) -> None:
        """Release what the node holds (buses, files); called once at the end of every run."""


def resolve_parameters(
    node_cls: type[NodeClass],
    name: str,
    files: Sequence[Path],
    overrides: Mapping[str, Any],
    source: str = "--set",
    defaults: Sequence[Path] | None = None,
) -> paramfile.ParamSet:
    """A node's parameter values: its class's DEFAULTS, then the run's ``files``, then ``overrides``.

    The class's defaults are keyed by its default NAME, the run's files by this instance's
    ``name``; the result's ``explicit`` holds what the run gave this node by name (file entries
    naming it, overrides), which the node must declare (:meth:`HostBase.check_consumed`).
    """
    params = paramfile.for_node(node_cls.NAME, node_cls.DEFAULTS if defaults is None else defaults)
    given = paramfile.for_node(name, files)
    params.merge(given)
    params.update(overrides, source)
    params.explicit = given.explicit | set(overrides)
    return params


class HostBase(abc.ABC):
    """What both hosts share: the node's name, resolved parameters and their declaration.

    A host subclass implements the messaging calls of :class:`Host` and, where its middleware
    declares parameters itself (rclpy), :meth:`_declare`.
    """

    def __init__(self, name: str, params: paramfile.ParamSet, types: MessageBackend) -> None:
        self._name = name
        self._params = params
        self._types = types
        self._consumed: set[str] = set()

    @property
    def name(self) -> str:
        return self._name

    @property
    def types(self) -> MessageBackend:
        return self._types

    @property
    def parameter_values(self) -> dict[str, Any]:
        """Every parameter value this node was given (defaults, files, overrides), flat."""
        return dict(self._params.values)

    def parameters(self, schema: type[T], prefix: str = "") -> T:
        values: dict[str, Any] = {}
        sources: dict[str, str] = {}
        for s in specs(schema):
            full = f"{prefix}.{s.name}" if prefix else s.name
            self._consumed.add(full)
            value = self._declare(full, s, self._params.values.get(full))
            if value is not None:
                values[s.name] = value
                sources[s.name] = self._params.sources.get(full, f"parameter {self._name}.{full}")
        return build(schema, values, sources, allow_unknown=True)

    # ---- what each host implements (the messaging calls of Host) ------------------------------
    @property
    @abc.abstractmethod
    def logger(self) -> Logger: ...

    @abc.abstractmethod
    def create_publisher(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Publisher[M]: ...

    @abc.abstractmethod
    def create_subscription(
        self, msg_type: type[M], topic: str, callback: Callable[[M], None], qos: Qos = RELIABLE
    ) -> None: ...

    def hold_newest(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Newest[M]:
        newest: Newest[M] = Newest()
        now = self.now_ns

        def keep(msg: M) -> None:
            newest.message = msg
            newest.received = now()

        self.create_subscription(msg_type, topic, keep, qos)
        return newest

    @abc.abstractmethod
    def create_timer(self, period: float, callback: Callable[[], None]) -> Timer: ...

    @abc.abstractmethod
    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None: ...

    @abc.abstractmethod
    def create_client(self, srv_type: type[Any], name: str) -> Client: ...

    @abc.abstractmethod
    def now_ns(self) -> int: ...

    @abc.abstractmethod
    def request_stop(self, reason: str) -> None: ...

    # ---- parameters ---------------------------------------------------------------------------
    def _declare(self, full: str, spec: Spec, resolved: Any) -> Any:
        """The value of parameter ``full`` given its resolved value (None: none); the embedded host keeps it."""
        return resolved

    def declared(self) -> set[str]:
        """Every parameter the node declared so far."""
        return set(self._consumed)

    def unconsumed(self) -> list[str]:
        """Parameters the run gave this node by name that no schema declared."""
        return sorted(self._params.explicit - self._consumed)

    def check_consumed(self) -> None:
        """Refuse a parameter the run gave this node by name that the node does not have."""
        left = self.unconsumed()
        if left:
            where = self._params.sources.get(left[0], "--set")
            raise ParameterError(f"{where}: node {self._name!r} has no parameter {left[0]!r}")


def package_file(package: str, relative: str) -> Path:
    """A data file shipped inside a Python package (defaults YAML, DBC, scenarios)."""
    return Path(str(resources.files(package).joinpath(relative)))
