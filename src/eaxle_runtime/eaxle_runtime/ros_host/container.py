"""Several node classes in one ROS 2 process: the Python counterpart of a component container.

``ros2 run eaxle_bringup controller`` hosts the supervisor, the allocator and the CAN bridge in one
process. Inside, they form an embedded graph (:class:`ContainerGraph`, built on
:class:`~eaxle_runtime.graph.Graph` with rclpy's message classes): a message one hosted node
publishes reaches the others in-process, FIFO, before any later timer fires — the embedded
graph's contract, no serialization, no executor round. Towards ROS 2:

* every hosted node is its own rclpy node (``ros2 node list``, its parameters declared with their
  descriptors, ``ros2 param get``, its logger and services);
* each topic a hosted node publishes has one rclpy publisher, which gets every message as it is
  published, before the in-process subscribers (so an AxleCommand leaves the process first);
* each topic the hosted nodes subscribe to and none of them publishes has one rclpy subscription
  (on the first subscriber's node), whose messages enter the graph. A topic a hosted node
  publishes is therefore not read from other processes.
* the deadline policy: the plant's step topics (AxleState, VehicleState, DriverInput) are read
  keep-last 1. A controller that fell behind (a loaded machine, a long solve) finds only the
  newest step waiting and computes that one with the latest inputs, instead of working through a
  queue of steps whose deadlines have passed. A plant in lockstep never has more than one step
  outstanding, so there nothing is skipped; the recorder keeps every message with its own QoS.
  After skipped steps a timer that missed several periods fires once, at its last due time (the
  bridge's cyclic CAN frames are not sent in a burst). The process logs at its end how many
  steps it computed and skipped.

The clock (``--clock``):

* ``stamps`` (default, a simulated plant): the graph's time follows the header stamps of what comes
  in from outside, the plant's step messages. A message stamped ``s`` first fires the timers due
  before ``s``, then is delivered at time ``s``; once the step topic's message (``AXLE_STATE``,
  published last of each plant step) is in, the timers due at ``s`` fire. That is the embedded
  graph's order at every instant, with no ``/clock`` subscription and no rclpy timer. Start the
  controller before or with the plant (the plant waits for its subscribers).
* ``ros``: the first hosted node's ROS clock — the system clock, or ``/clock`` with
  ``use_sim_time`` — for a controller on a bus with real ECUs.

Parameters come as for ``ros2 run`` of each node: their classes' defaults, then ``--params-file``
entries for each node's name, then ``-p`` values, which apply to every hosted node that declares
them (and are refused if none does).
"""

from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NoReturn

from rclpy.context import Context
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.utilities import remove_ros_args

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError
from eaxle_runtime.backend import RosidlBackend
from eaxle_runtime.graph import EmbeddedHost, Graph
from eaxle_runtime.host import NodeClass, resolve_parameters
from eaxle_runtime.interface import AXLE_STATE, DRIVER_INPUT, TOPICS, VEHICLE_STATE
from eaxle_runtime.ros_host import (
    IDLE,
    OnRclpyNode,
    Outbound,
    init_context,
    qos_profile,
    rclpy_declared,
    sim_time_override,
)
from eaxle_runtime.ros_host.spin import Spinner
from eaxle_runtime.rosargs import parameter_arguments
from eaxle_runtime.rosmain import Signals, load
from eaxle_runtime.schedule import NS

CLOCKS = ("stamps", "ros")
#: the topic whose message ends a plant step (the clock of ``stamps``)
STEP_TOPIC = AXLE_STATE.name
_DECLARED = {spec.name: spec.qos for spec in TOPICS}
#: the plant's step topics: read keep-last 1, so a controller that fell behind computes the newest step
LATEST_ONLY = frozenset(spec.name for spec in (AXLE_STATE, VEHICLE_STATE, DRIVER_INPUT))


@dataclasses.dataclass(frozen=True)
class Options:
    """The controller's own command line (before ``--ros-args``)."""

    nodes: tuple[str, ...]
    clock: str


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise ParameterError(message)


def options(prog: str, targets: Mapping[str, str], default: Sequence[str], args: Sequence[str]) -> Options:
    """Parse the non-ROS arguments of ``args`` (``args[0]`` is the program)."""
    parser = _Parser(prog=prog, description="Several eaxle nodes in one ROS 2 process (an in-process graph).")
    parser.add_argument("--nodes", default=",".join(default),
                        help=f"comma-separated node classes to host, of {', '.join(targets)} (default: %(default)s)")
    parser.add_argument("--clock", choices=CLOCKS, default="stamps",
                        help="stamps: follow the plant's message stamps; ros: the ROS clock (default: %(default)s)")
    ns = parser.parse_args(remove_ros_args(list(args))[1:])  # fmt: skip
    nodes = tuple(n for n in ns.nodes.split(",") if n)
    unknown = [n for n in nodes if n not in targets]
    if unknown or not nodes or len(set(nodes)) != len(nodes):
        raise ParameterError(f"--nodes {ns.nodes!r}: name each of {', '.join(targets)} at most once")
    return Options(nodes, ns.clock)


class ContainedHost(OnRclpyNode, EmbeddedHost):
    """A hosted node: the graph's messaging, timers and clock; its own rclpy node's parameters, logger, services."""

    def __init__(self, graph: ContainerGraph, node: Node, params: paramfile.ParamSet, shared: set[str]) -> None:
        super().__init__(graph, str(node.get_name()), params, {})
        self.node = node
        self._shared = shared  # -p names every hosted node is given

    def unconsumed(self) -> list[str]:
        return [n for n in rclpy_declared(self.node, super().unconsumed()) if n not in self._shared]

    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None:
        super().create_service(srv_type, name, callback)  # in-process clients
        self.node.create_service(self.types.of(srv_type), name, callback)


def _to_ros(out: Outbound) -> Callable[[int, Any], None]:
    """A graph sink handing each message of the topic to its rclpy publisher."""

    def sink(t_ns: int, msg: Any) -> None:
        out.publish(msg)

    return sink


class ContainerGraph(Graph):
    """The hosted nodes' in-process graph, its rclpy endpoints and its clock (module docstring)."""

    def __init__(self, clock: str) -> None:
        super().__init__(backend=RosidlBackend())
        self.clock = clock
        self.outbound: list[Outbound] = []
        self.rclpy_nodes: dict[str, Node] = {}
        self._last_step: int | None = None  # stamp of the last plant step taken (clock stamps)
        self._step_ns: int | None = None  # the plant's step period, as its stamps show it
        self.steps = 0
        self.skipped = 0

    def add_ros(self, node_cls: type[NodeClass], node: Node, params: paramfile.ParamSet, shared: set[str]) -> Any:
        """Construct ``node_cls`` on its rclpy ``node`` with its resolved parameters."""
        host = ContainedHost(self, node, params, shared)
        self.rclpy_nodes[host.name] = node
        instance = self.nodes[host.name] = node_cls(host)
        self.hosts[host.name] = host
        host.check_consumed()
        return instance

    def declared(self) -> set[str]:
        """Every parameter some hosted node declared."""
        return {name for host in self.hosts.values() for name in host.declared()}

    def wire(self) -> None:
        """One rclpy publisher per published topic, one subscription per topic only subscribed (the step topic last)."""
        inbound = []
        for name, top in self.topics.items():
            declared = _DECLARED.get(name, top.qos)
            cls = self.backend.of(top.msg_type)
            if top.publishers:
                qos = qos_profile(declared)
                out = Outbound(self.rclpy_nodes[top.publishers[0]].create_publisher(cls, name, qos), name)
                self.outbound.append(out)
                top.add_sink(_to_ros(out))
            elif top.readers():
                qos = qos_profile(dataclasses.replace(declared, depth=1) if name in LATEST_ONLY else declared)
                inbound.append((name == STEP_TOPIC, name, top, cls, qos))
        for _, name, top, cls, qos in sorted(inbound, key=lambda entry: entry[0]):
            node = self.rclpy_nodes[top.readers()[0]]
            node.create_subscription(cls, name, self._inbound(top, name == STEP_TOPIC), qos)

    def _inbound(self, top: Any, step: bool) -> Callable[[Any], None]:
        publish = self._publisher(top)
        if self.clock != "stamps":
            return publish  # at the time the loop set

        def on_msg(msg: Any) -> None:
            header = getattr(msg, "header", None)
            if header is None:
                publish(msg)
                return
            s = header.stamp.sec * NS + header.stamp.nanosec
            if s > self.now_ns:
                self.advance(s - 1, self._behind(s))  # the timers due before this instant
                self.now_ns = s
            publish(msg)
            if step:
                self.advance(s)  # the plant's step is in: the timers of its instant
                self._stepped(s)

        return on_msg

    def _behind(self, s: int) -> bool:
        """True when ``s`` is more than one plant step after the last step taken: steps were skipped."""
        last, period = self._last_step, self._step_ns
        return last is not None and period is not None and s - last > period

    def _stepped(self, s: int) -> None:
        """Learn the plant's step period (the smallest stamp gap) and count the steps skipped."""
        last = self._last_step
        if last is not None and s > last:
            gap = s - last
            if self._step_ns is None or gap < self._step_ns:
                self._step_ns = gap
            self.skipped += gap // self._step_ns - 1
        self._last_step = s
        self.steps += 1

    def advance(self, t_ns: int, latest: bool = False) -> None:
        """Fire every timer due at or before ``t_ns`` in (time, registration) order; the clock is then ``t_ns``.

        ``latest`` (the deadline policy, when plant steps were skipped): a timer due several times
        by ``t_ns`` fires once, at its last due time, as a real-time timer that missed its periods
        does, instead of in a burst for every period missed.
        """
        timers = self.timers
        while self._stop is None and (due := timers.pop_due(t_ns)) is not None:
            when, timer = due
            if latest and when + timer.period_ns <= t_ns:
                continue  # due again by t_ns: only the last counts
            self.now_ns = when
            self._busy = True
            try:
                timer.callback()
            finally:
                self._busy = False
            if self._queue:
                self._drain()
        self.now_ns = max(self.now_ns, t_ns)

    def report(self, logger: Any) -> None:
        """Log the plant steps computed and those skipped because newer ones were waiting."""
        if self.clock == "stamps" and self.steps:
            log = logger.warning if self.skipped else logger.info
            log(f"computed {self.steps} plant steps; skipped {self.skipped} (a newer step was waiting)")


class ContainerProcess:
    """The controller process: the node classes of ``nodes`` in one :class:`ContainerGraph`."""

    def __init__(
        self, context: Context, targets: Mapping[str, str], default: Sequence[str], prog: str, args: list[str]
    ) -> None:
        init_context(context, args)  # first: a bad parameter file or ROS argument is its one line
        opts = options(prog, targets, default, args)
        classes: list[type[NodeClass]] = [load(targets[name]) for name in opts.nodes]
        files, given = parameter_arguments(args)
        self.context = context
        self.graph = ContainerGraph(opts.clock)
        self.outbound = self.graph.outbound
        self.nodes: list[Node] = []
        try:
            for cls in classes:
                if opts.clock == "stamps":  # the rclpy clocks go unused: no /clock subscription
                    overrides = [Parameter("use_sim_time", Parameter.Type.BOOL, False)]
                else:
                    overrides = sim_time_override(cls.NAME, args)
                node = Node(cls.NAME, context=context, parameter_overrides=overrides)
                self.nodes.append(node)
                if opts.clock == "ros" and len(self.nodes) == 1:
                    self.graph.now_ns = self._clock_ns()  # timers count from now
                params = resolve_parameters(cls, str(node.get_name()), files, given, "--ros-args -p")
                self.graph.add_ros(cls, node, params, set(given))
            unused = sorted(set(given) - self.graph.declared() - {"use_sim_time"})
            if unused:
                hosted = ", ".join(opts.nodes)
                raise ParameterError(f"--ros-args -p {unused[0]}: no node of {hosted} has this parameter")
            self.graph.wire()
        except BaseException:
            self.close()
            for node in self.nodes:
                node.destroy_node()
            raise

    def _clock_ns(self) -> int:
        return int(self.nodes[0].get_clock().now().nanoseconds)

    def run(self, spinner: Spinner, signals: Signals) -> None:
        graph = self.graph
        ros_clock = graph.clock == "ros"
        wall = ros_clock and not self.nodes[0].get_parameter("use_sim_time").value
        while self.context.ok() and not signals.stop and not graph.stopping():
            wait = IDLE
            if ros_clock:
                now = self._clock_ns()
                graph.advance(now)
                if wall and (next_ns := graph.timers.next_time()) is not None:
                    wait = min(IDLE, max(0.0, (next_ns - now) / NS))
            spinner.spin_once(wait)

    def close(self) -> None:
        if self.nodes:
            self.graph.report(self.nodes[0].get_logger())
        self.graph.close()
