"""The rclpy host: any node class of the graph as a ROS 2 node.

This module and the nodes' ``main()`` are the only places that import rclpy. It wraps
``rclpy.node.Node`` generically: parameters are declared from the node's schema with descriptors
(description with unit, ranges, read-only), their defaults from the node class's ``DEFAULTS``
files and their values from ROS's own parameter overrides (``--ros-args --params-file F``,
``-p name:=value``); a parameter given to the node by name that it does not declare is refused, as
in the embedded graph (:class:`~eaxle_runtime.host.HostBase`). Messages are the rosidl classes of
the typed ones the node declares (:class:`~eaxle_runtime.backend.RosidlBackend`); QoS comes from
the node's declarations; the other nodes run on ``use_sim_time`` (on by default).

The clock source (the plant, ``main(SimNode, clock_source=True)``) keeps its own simulated clock:
its host fires the node's timers in (time, registration) order with the embedded graph's
:class:`~eaxle_runtime.schedule.TimerQueue`, publishes ``rosgraph_msgs/Clock`` before each step
and, with ``clock.lockstep``, waits until every ``clock.lockstep_topics`` topic has answered the
step (a message whose header stamp is at least the step's time) before the next one, with a
timeout. A ROS run then follows the embedded run's schedule.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError, Spec
from eaxle_runtime.backend import RosidlBackend
from eaxle_runtime.clock_source import PREFIX as CLOCK_PREFIX
from eaxle_runtime.clock_source import ClockSourceParams, lockstep_entry
from eaxle_runtime.host import RELIABLE, HostBase, NodeClass, Publisher, Qos, package_file, resolve_parameters
from eaxle_runtime.interface import CLOCK
from eaxle_runtime.messages import Clock
from eaxle_runtime.rosargs import parameter_arguments
from eaxle_runtime.schedule import NS, TimerQueue

M = TypeVar("M")
ACK_TIMEOUT = 5.0  # s a closing node waits for its readers to acknowledge what it published
_TYPES = {
    bool: Parameter.Type.BOOL, int: Parameter.Type.INTEGER, float: Parameter.Type.DOUBLE, str: Parameter.Type.STRING,
    tuple[bool, ...]: Parameter.Type.BOOL_ARRAY, tuple[int, ...]: Parameter.Type.INTEGER_ARRAY,
    tuple[float, ...]: Parameter.Type.DOUBLE_ARRAY, tuple[str, ...]: Parameter.Type.STRING_ARRAY,
}  # fmt: skip


def qos_profile(q: Qos) -> QoSProfile:
    """Our QoS declaration as an rclpy profile (keep-last)."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=q.depth,
        reliability=ReliabilityPolicy.RELIABLE if q.reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if q.durability == "transient_local" else DurabilityPolicy.VOLATILE,
    )


def descriptor(s: Spec) -> ParameterDescriptor:
    """A ROS 2 parameter descriptor with the schema's description, unit, range and read-only flag."""
    unit = f" [{s.unit}]" if s.unit and s.unit != "1" else ""
    d = ParameterDescriptor(
        name=s.name,
        type=_TYPES[s.type].value,
        description=f"{s.description}{unit}",
        read_only=s.read_only,
    )
    if s.choices:
        d.additional_constraints = "one of " + ", ".join(s.choices)
    if s.type is float and (s.low is not None or s.high is not None):
        low = -math.inf if s.low is None else float(s.low)
        high = math.inf if s.high is None else float(s.high)
        d.floating_point_range = [FloatingPointRange(from_value=low, to_value=high, step=0.0)]
    elif s.type is int and (s.low is not None or s.high is not None):
        low_i = -(2**63) if s.low is None else int(s.low)
        high_i = 2**63 - 1 if s.high is None else int(s.high)
        d.integer_range = [IntegerRange(from_value=low_i, to_value=high_i, step=1)]
    return d


class _Client:
    def __init__(self, client: Any) -> None:
        self._client = client

    def call_async(self, request: Any, on_response: Callable[[Any], None]) -> None:
        future = self._client.call_async(request)
        future.add_done_callback(lambda f: on_response(f.result()))


class RosHost(HostBase):
    """The :class:`~eaxle_runtime.host.Host` of a node class inside an ``rclpy.node.Node``."""

    def __init__(self, node: Node, params: paramfile.ParamSet, clock_source: bool = False) -> None:
        super().__init__(str(node.get_name()), params, RosidlBackend())
        self.node = node
        self.clock_source = clock_source
        self.sim_now_ns = 0
        self.timers = TimerQueue()
        self.stop_reason: str | None = None
        self.publishers: list[Any] = []
        self.subscribed: set[str] = set()
        # called after the node's own callback for the topic (the clock source's answer tracking)
        self.after_callback: dict[str, Callable[[Any], None]] = {}

    @property
    def logger(self) -> Any:
        return self.node.get_logger()

    def _declare(self, full: str, spec: Spec, resolved: Any) -> Any:
        desc = descriptor(spec)
        desc.name = full
        try:
            if resolved is None:
                param = self.node.declare_parameter(full, _TYPES[spec.type], desc)
            else:
                param = self.node.declare_parameter(full, resolved, desc)
        except Exception as exc:  # rclpy's InvalidParameterValueException & co.
            raise ParameterError(f"ROS parameter {self.name}.{full}: {exc}; allowed {spec.range_text()}") from exc
        value = param.value
        return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value

    def unconsumed(self) -> list[str]:
        """As the embedded host's, less the parameters rclpy declares itself (``use_sim_time``, …)."""
        return [name for name in super().unconsumed() if not self.node.has_parameter(name)]

    def create_publisher(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Publisher[M]:
        pub = self.node.create_publisher(self.types.of(msg_type), topic, qos_profile(qos))
        self.publishers.append(pub)
        return pub  # type: ignore[no-any-return]

    def create_subscription(
        self, msg_type: type[M], topic: str, callback: Callable[[M], None], qos: Qos = RELIABLE
    ) -> None:
        hooks = self.after_callback

        def deliver(msg: Any) -> None:
            callback(msg)
            hook = hooks.get(topic)
            if hook is not None:
                hook(msg)

        self.subscribed.add(topic)
        self.node.create_subscription(self.types.of(msg_type), topic, deliver, qos_profile(qos))

    def create_timer(self, period: float, callback: Callable[[], None]) -> Any:
        if not self.clock_source:
            return self.node.create_timer(period, callback)
        return self.timers.add(self.sim_now_ns, period, callback, self.name)

    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None:
        self.node.create_service(self.types.of(srv_type), name, callback)

    def create_client(self, srv_type: type[Any], name: str) -> _Client:
        return _Client(self.node.create_client(self.types.of(srv_type), name))

    def now_ns(self) -> int:
        if self.clock_source:
            return self.sim_now_ns
        return int(self.node.get_clock().now().nanoseconds)

    def request_stop(self, reason: str) -> None:
        if self.stop_reason is None:
            self.stop_reason = reason
            self.logger.info(f"stopping: {reason}")


class ClockSource:
    """Steps the clock source's timers on simulated time and publishes ``/clock``."""

    def __init__(self, host: RosHost, executor: Any, params: ClockSourceParams) -> None:
        self.host = host
        self.executor = executor
        self.p = params
        node = host.node
        self._clock = host.types.of(Clock)
        self.clock_pub = node.create_publisher(self._clock, CLOCK.name, qos_profile(CLOCK.qos))
        self.answers: dict[str, int] = {}  # latest answer stamp per topic
        self.periods: dict[str, int] = {}  # ns: the topic answers the steps at multiples of it (0: every step)
        self.timeouts = 0
        self.stepped = False  # no answer is owed before the first step
        for item in params.lockstep_topics if params.lockstep else ():
            topic, typename, period = lockstep_entry(item)
            self.answers[topic] = -1
            self.periods[topic] = round(period * NS)
            if topic in host.subscribed:  # counted once the node's own callback has taken the message
                host.after_callback[topic] = self._answered(topic)
            else:
                cls = RosidlBackend.named(typename)
                node.create_subscription(cls, topic, self._answered(topic), QoSProfile(depth=10))

    def _answered(self, topic: str) -> Callable[[Any], None]:
        def on_msg(msg: Any) -> None:
            stamped = getattr(msg, "header", msg)  # a message with a header, or a Header itself
            stamp = int(stamped.stamp.sec) * NS + int(stamped.stamp.nanosec)
            self.answers[topic] = max(self.answers[topic], stamp)

        return on_msg

    def _spin_until(self, done: Callable[[], bool], timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not done():
            if time.monotonic() > deadline or not rclpy.ok():
                return False
            self.executor.spin_once(timeout_sec=0.0005)
        return True

    def _started(self) -> bool:
        """/clock has its subscribers, the node's every publisher a subscriber, every answer a publisher."""
        node = self.host.node
        if self.clock_pub.get_subscription_count() < self.p.wait_for_subscribers:
            return False
        if self.p.wait_for_subscribers and any(p.get_subscription_count() == 0 for p in self.host.publishers):
            return False
        return all(node.count_publishers(topic) > 0 for topic in self.answers)

    def run(self) -> None:
        """Step until the node asks to stop, ROS shuts down or no timers are left."""
        host = self.host
        if not self._spin_until(self._started, self.p.start_timeout):
            host.logger.warning("start timeout: stepping without every subscriber/answerer present")
        self._spin_until(lambda: False, self.p.start_delay)
        wall0 = time.monotonic()
        sim0 = host.sim_now_ns
        timers = host.timers
        while rclpy.ok() and host.stop_reason is None and (due := timers.pop_due()) is not None:
            t, timer = due
            if t != host.sim_now_ns:
                self._before_step(t, sim0, wall0)
            timer.callback()
            self.executor.spin_once(timeout_sec=0.0)
        if self.timeouts:
            host.logger.warning(f"{self.timeouts} steps went ahead after a lockstep timeout")

    def _before_step(self, t: int, sim0: int, wall0: float) -> None:
        host = self.host
        if self.answers and self.stepped:
            last = host.sim_now_ns
            due = [topic for topic, period in self.periods.items() if period == 0 or last % period == 0]
            if due and not self._spin_until(
                lambda: all(self.answers[topic] >= last for topic in due), self.p.lockstep_timeout
            ):
                self.timeouts += 1
        if self.p.rate > 0:
            delay = wall0 + (t - sim0) / NS / self.p.rate - time.monotonic()
            if delay > 0:
                self._spin_until(lambda: False, delay)
        host.sim_now_ns = t
        self.stepped = True
        self.clock_pub.publish(self._clock(clock=host.types.time(t)))


def main(node_cls: type[NodeClass], clock_source: bool = False, argv: Sequence[str] | None = None) -> int:
    """Run ``node_cls`` as a ROS 2 node until Ctrl-C, shutdown or its stop request (``ros2 run``)."""
    args = list(sys.argv if argv is None else argv)
    rclpy.init(args=args)
    overrides = []
    if not clock_source and "use_sim_time" not in " ".join(args):
        overrides.append(Parameter("use_sim_time", Parameter.Type.BOOL, True))
    node = Node(node_cls.NAME, parameter_overrides=overrides)
    defaults = [*node_cls.DEFAULTS]
    if clock_source:
        defaults.append(package_file("eaxle_runtime", "config/clock_source.yaml"))
    files, given = parameter_arguments(args)
    instance: Any = None
    try:
        params = resolve_parameters(node_cls, str(node.get_name()), files, given, "--ros-args -p", defaults=defaults)
        try:
            from rclpy.experimental import EventsExecutor

            executor: Any = EventsExecutor()
        except ImportError:
            executor = SingleThreadedExecutor()
        host = RosHost(node, params, clock_source=clock_source)
        instance = node_cls(host)
        clock = ClockSource(host, executor, host.parameters(ClockSourceParams, CLOCK_PREFIX)) if clock_source else None
        host.check_consumed()
        executor.add_node(node)
        if clock is not None:
            clock.run()
        else:
            while rclpy.ok() and host.stop_reason is None:
                executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterError, OSError) as exc:  # bad parameters, a bus that cannot open: one log line, status 2
        node.get_logger().error(" ".join(str(exc).split()))
        return 2
    finally:
        if instance is not None:
            instance.close()
            # reliable data still on its way must reach its readers (ros2 bag record) before we go
            for pub in host.publishers:
                pub.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT))
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
