"""The rclpy host: any node class of the graph as a ROS 2 node, and the process around it.

:class:`RosHost` wraps ``rclpy.node.Node`` generically: parameters are declared from the node's
schema with descriptors (description with unit, ranges, read-only), their defaults from the node
class's ``DEFAULTS`` files and their values from ROS's own parameter overrides (``--ros-args
--params-file F``, ``-p name:=value``); a parameter given to the node by name that it does not
declare is refused, as in the embedded graph (:class:`~eaxle_runtime.host.HostBase`). Messages are
the rosidl classes of the typed ones the node declares (:class:`~eaxle_runtime.backend.RosidlBackend`);
QoS comes from the node's declarations. Every publisher counts what it publishes; at the end the
process waits for its readers' acknowledgements and logs the counts.

Timers are not rclpy timers: the host fires them with the embedded graph's
:class:`~eaxle_runtime.schedule.TimerQueue`, in (time, registration) order, on the node's clock:

* the clock source (the plant, ``clock_source=True``) keeps its own simulated clock
  (:class:`ClockSource`): it publishes ``rosgraph_msgs/Clock`` before each step, paces the steps
  to the wall clock (``clock.rate``) and, with ``clock.lockstep``, waits until every
  ``clock.lockstep_topics`` topic has answered the step (a message stamped at least the step's
  time) — as fast as they answer (``rate`` 0, with ``lockstep_timeout``) or until the next step's
  deadline in real time (then it steps with the inputs it holds and counts the miss); the first
  step's answers are awaited up to ``clock.start_timeout`` and real time starts once they are in,
  so discovery still under way between the processes costs no deadline. Before its
  first step it waits until ``/clock`` has its subscribers and its answers their publishers, then
  publishes a time just after its start (1 ns) and waits until its topics have their subscribers
  (``clock.subscribers``: per topic, ``ros2 bag record`` included, which on simulated time
  subscribes only once it has a time), so the bag holds every message published;
* every other node runs on its ROS clock: ``/clock`` with ``use_sim_time`` (on unless the node's
  parameters say otherwise), else the system clock. During a timer callback ``now_ns()`` is the
  timer's due time, as in the embedded graph.

:class:`NodeProcess` is one node class in one process (``ros2 run``); :func:`run` is the life of
such a process (signals, one-line errors, the flush: :mod:`eaxle_runtime.rosmain`).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any, Protocol, TypeVar

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from eaxle_params import paramfile
from eaxle_params.schema import ParameterError, Spec
from eaxle_runtime.backend import RosidlBackend
from eaxle_runtime.clock_source import PREFIX as CLOCK_PREFIX
from eaxle_runtime.clock_source import ClockSourceParams, lockstep_entry, subscriber_entry
from eaxle_runtime.host import RELIABLE, HostBase, NodeClass, Publisher, Qos, package_file, resolve_parameters
from eaxle_runtime.interface import CLOCK
from eaxle_runtime.messages import Clock
from eaxle_runtime.ros_host.spin import Spinner, spinner
from eaxle_runtime.rosargs import parameter_arguments
from eaxle_runtime.rosmain import EXIT_BAD_INPUT, Signals
from eaxle_runtime.schedule import NS, TimerQueue

M = TypeVar("M")
ACK_TIMEOUT = 5.0  # s a closing process waits for its readers to acknowledge what it published
ACK_SLICE = 0.02  # s per wait, so that a second signal is seen while waiting
IDLE = 0.1  # s the longest wait for work (a signal is handled within it)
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


def declare(node: Node, full: str, spec: Spec, resolved: Any) -> Any:
    """Declare parameter ``full`` on ``node`` with its descriptor; its value (rclpy's overrides win)."""
    desc = descriptor(spec)
    desc.name = full
    empty = isinstance(resolved, (list, tuple)) and not resolved  # rclpy cannot tell an empty list's type
    try:
        if resolved is None or empty:
            param = node.declare_parameter(full, _TYPES[spec.type], desc)
        else:
            param = node.declare_parameter(full, resolved, desc)
    except Exception as exc:  # rclpy's InvalidParameterValueException & co.
        raise ParameterError(f"ROS parameter {node.get_name()}.{full}: {exc}; allowed {spec.range_text()}") from exc
    value = [] if empty and param.value is None else param.value
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, "tolist") else value


def rclpy_declared(node: Node, names: list[str]) -> list[str]:
    """``names`` less the parameters rclpy declares itself (``use_sim_time``, …)."""
    return [name for name in names if not node.has_parameter(name)]


class Outbound:
    """An rclpy publisher that counts what it publishes (for the flush and the log at the end)."""

    __slots__ = ("count", "msg_type", "pub", "topic")

    def __init__(self, pub: Any, topic: str) -> None:
        self.pub = pub
        self.topic = topic
        self.msg_type = pub.msg_type
        self.count = 0

    def publish(self, msg: Any) -> None:
        self.count += 1
        self.pub.publish(msg)

    def get_subscription_count(self) -> int:
        """The matched subscriptions, as rclpy's publisher counts them."""
        return int(self.pub.get_subscription_count())


class _Client:
    def __init__(self, client: Any) -> None:
        self._client = client

    def call_async(self, request: Any, on_response: Callable[[Any], None]) -> None:
        future = self._client.call_async(request)
        future.add_done_callback(lambda f: on_response(f.result()))


class OnRclpyNode:
    """A host's logger and parameter declarations on its rclpy node (with descriptors)."""

    node: Node

    @property
    def logger(self) -> Any:
        return self.node.get_logger()

    def _declare(self, full: str, spec: Spec, resolved: Any) -> Any:
        return declare(self.node, full, spec, resolved)


class RosHost(OnRclpyNode, HostBase):
    """The :class:`~eaxle_runtime.host.Host` of a node class inside an ``rclpy.node.Node``."""

    def __init__(self, node: Node, params: paramfile.ParamSet, clock_source: bool = False) -> None:
        super().__init__(str(node.get_name()), params, RosidlBackend())
        self.node = node
        self.clock_source = clock_source
        self.sim_now_ns = 0
        self.timers = TimerQueue()
        self._timer_now: int | None = None  # the due time of the timer being fired
        self._clock = node.get_clock()
        self.stop_reason: str | None = None
        self.outbound: list[Outbound] = []
        self.subscribed: set[str] = set()
        # called after the node's own callback for the topic (the clock source's answer tracking)
        self.after_callback: dict[str, Callable[[Any], None]] = {}

    def unconsumed(self) -> list[str]:
        """As the embedded host's, less the parameters rclpy declares itself (``use_sim_time``, …)."""
        return rclpy_declared(self.node, super().unconsumed())

    def create_publisher(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Publisher[M]:
        out = Outbound(self.node.create_publisher(self.types.of(msg_type), topic, qos_profile(qos)), topic)
        self.outbound.append(out)
        return out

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
        """A timer on the grid of its period (first due at the next multiple of it), as in the embedded
        graph, whose timers start at 0; a node that first saw the clock source's time before the
        first step (1 ns) keeps that schedule."""
        now = self.now_ns()
        return self.timers.add(now - now % max(1, round(period * NS)), period, callback, self.name)

    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None:
        self.node.create_service(self.types.of(srv_type), name, callback)

    def create_client(self, srv_type: type[Any], name: str) -> _Client:
        return _Client(self.node.create_client(self.types.of(srv_type), name))

    def clock_ns(self) -> int:
        """The node's ROS clock (``/clock`` with use_sim_time, else the system clock)."""
        return int(self._clock.now().nanoseconds)

    def now_ns(self) -> int:
        if self.clock_source:
            return self.sim_now_ns
        if self._timer_now is not None:
            return self._timer_now
        return self.clock_ns()

    def fire_due(self, now_ns: int) -> None:
        """Fire every timer due at or before ``now_ns``, in (time, registration) order."""
        timers = self.timers
        while self.stop_reason is None and (due := timers.pop_due(now_ns)) is not None:
            self._timer_now, timer = due
            try:
                timer.callback()
            finally:
                self._timer_now = None

    def request_stop(self, reason: str) -> None:
        if self.stop_reason is None:
            self.stop_reason = reason
            self.logger.info(f"stopping: {reason}")


class ClockSource:
    """Steps the clock source's timers on simulated time and publishes ``/clock`` (module docstring)."""

    def __init__(self, host: RosHost, params: ClockSourceParams) -> None:
        self.host = host
        self.p = params
        node = host.node
        self._clock = host.types.of(Clock)
        self.clock_pub = node.create_publisher(self._clock, CLOCK.name, qos_profile(CLOCK.qos))
        self.expected = dict(subscriber_entry(item) for item in params.subscribers)
        self.answers: dict[str, int] = {}  # latest answer stamp per topic
        self.periods: dict[str, int] = {}  # ns: the topic answers the steps at multiples of it (0: every step)
        self.missed: dict[str, int] = {}  # steps that went ahead without the topic's answer
        self.steps = 0
        for item in params.lockstep_topics if params.lockstep else ():
            topic, typename, period = lockstep_entry(item)
            self.answers[topic] = -1
            self.periods[topic] = round(period * NS)
            self.missed[topic] = 0
            if topic in host.subscribed:  # counted once the node's own callback has taken the message
                host.after_callback[topic] = self._answered(topic)
            else:
                cls = RosidlBackend.named(typename)
                node.create_subscription(cls, topic, self._answered(topic), QoSProfile(depth=10))
        self._spinner: Spinner | None = None
        self._signals: Signals | None = None
        self._wall0 = 0.0  # wall time (monotonic) of the first step, once stepping
        self._sim0 = 0  # its simulated time

    def _answered(self, topic: str) -> Callable[[Any], None]:
        def on_msg(msg: Any) -> None:
            stamped = getattr(msg, "header", msg)  # a message with a header, or a Header itself
            stamp = int(stamped.stamp.sec) * NS + int(stamped.stamp.nanosec)
            self.answers[topic] = max(self.answers[topic], stamp)

        return on_msg

    def _stopping(self) -> bool:
        signals = self._signals
        return (signals is not None and signals.stop) or not self.host.node.context.ok()

    def _spin_until(self, done: Callable[[], bool], deadline: float) -> bool:
        """Run callbacks until ``done()`` (True) or the wall-clock ``deadline`` or a stop (False)."""
        assert self._spinner is not None
        spin = self._spinner.spin_once
        while not done():
            left = deadline - time.monotonic()
            if left <= 0.0 or self._stopping():
                return False
            spin(min(left, IDLE))
        return True

    def missing(self, clock_only: bool = False) -> list[str]:
        """What the first step still waits for: subscribers per topic, publishers of the answers.

        ``clock_only``: the ``/clock`` subscribers and the answers' publishers only (what is there
        before the first time is published).
        """
        node = self.host.node
        out = []
        have = self.clock_pub.get_subscription_count()
        if have < self.p.wait_for_subscribers:
            out.append(f"{CLOCK.name} {have}/{self.p.wait_for_subscribers} subscribers")
        out += [f"{topic} no publisher" for topic in self.answers if node.count_publishers(topic) == 0]
        if clock_only:
            return out
        own = {pub.topic: pub for pub in self.host.outbound}
        for pub in own.values():  # the plant's own topics: subscriptions matched to its publishers
            want = self.expected.get(pub.topic, 1 if self.p.wait_for_subscribers else 0)
            have = pub.pub.get_subscription_count()
            if have < want:
                out.append(f"{pub.topic} {have}/{want} subscribers")
        for topic, want in self.expected.items():  # others' topics: subscriptions in the ROS graph
            if topic not in own and topic != CLOCK.name and (have := node.count_subscribers(topic)) < want:
                out.append(f"{topic} {have}/{want} subscribers")
        return out

    def _wait_start(self, missing: Callable[[], list[str]], deadline: float) -> bool:
        """Spin until nothing is ``missing()`` (a timeout warns and goes on); False: a stop came."""
        if not self._spin_until(lambda: not missing(), deadline):
            if self._stopping():
                return False
            self.host.logger.warning(f"start timeout: stepping without {', '.join(missing())}")
        return True

    def run(self, spinner: Spinner, signals: Signals) -> None:
        """Step until the node asks to stop, a signal, ROS shuts down or no timers are left."""
        self._spinner, self._signals = spinner, signals
        host = self.host
        start_deadline = time.monotonic() + self.p.start_timeout
        if not self._wait_start(lambda: self.missing(clock_only=True), start_deadline):
            return
        # ros2 bag record --use-sim-time subscribes to its topics only once it has a time other than
        # 0: a time before the first step, again while waiting (a reader that matched late gets it)
        before = self._clock(clock=host.types.time(host.sim_now_ns + 1))

        def missing() -> list[str]:
            self.clock_pub.publish(before)
            return self.missing()

        if not self._wait_start(missing, start_deadline):
            return
        if not self._spin_until(lambda: False, time.monotonic() + self.p.start_delay) and self._stopping():
            return
        pace = f"{self.p.rate:g}× real time" if self.p.rate > 0 else "as fast as answered"
        host.logger.info(f"stepping ({pace}{', lockstep' if self.answers else ''})")
        self._wall0, self._sim0 = time.monotonic(), host.sim_now_ns
        timers = host.timers
        while host.stop_reason is None and (due := timers.pop_due()) is not None:
            t, timer = due
            if t != host.sim_now_ns:
                self._before_step(t)
                if self._stopping():
                    break
            timer.callback()
        self.report()

    def _deadline(self, t: int) -> float:
        """The wall time (monotonic) of simulated time ``t`` in real time."""
        return self._wall0 + (t - self._sim0) / NS / self.p.rate

    def _before_step(self, t: int) -> None:
        host = self.host
        p = self.p
        if self.answers and self.steps:
            last = host.sim_now_ns
            first = self.steps == 1  # the first step's answers close the loop: real time starts with them
            due = [topic for topic, period in self.periods.items() if period == 0 or last % period == 0]
            if first:
                wait = time.monotonic() + p.start_timeout
            else:
                wait = self._deadline(t) if p.rate > 0 else time.monotonic() + p.lockstep_timeout
            if due and not self._spin_until(lambda: all(self.answers[topic] >= last for topic in due), wait):
                for topic in due:
                    self.missed[topic] += self.answers[topic] < last
            if first and p.rate > 0:
                self._wall0 += time.monotonic() - self._deadline(last)  # step `last` is due now
        if p.rate > 0:
            self._spin_until(lambda: False, self._deadline(t))
        host.sim_now_ns = t
        self.steps += 1
        self.clock_pub.publish(self._clock(clock=host.types.time(t)))

    def report(self) -> None:
        """Log how many steps went ahead without an answer (at their deadline, or after the timeout)."""
        if not self.answers:
            return
        when = "at their deadline" if self.p.rate > 0 else f"after {self.p.lockstep_timeout:g} s"
        counts = ", ".join(f"{topic} {n}" for topic, n in self.missed.items())
        log = self.host.logger.warning if any(self.missed.values()) else self.host.logger.info
        log(f"{self.steps} steps; went ahead without an answer {when}: {counts}")


class Process(Protocol):
    """What :func:`run` drives: the rclpy nodes of one process, their counting publishers and its loop."""

    nodes: list[Node]
    outbound: list[Outbound]

    def run(self, spinner: Spinner, signals: Signals) -> None: ...

    def close(self) -> None:
        """Close the node instances (buses, files)."""



def init_context(context: Context, args: list[str]) -> None:
    """``rclpy.init`` of ``context`` without rclpy's signal handlers; rcl's refusal as a ParameterError."""
    for path in parameter_arguments(args)[0]:
        paramfile.read(path)  # an unreadable or malformed file: our one line, before rcl's parser sees it
    try:
        rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rclpy's RCLError: rcl refused the ROS arguments
        raise ParameterError(f"ROS arguments {' '.join(args[1:])!r}: {exc}") from exc


def sim_time_override(name: str, args: list[str]) -> list[Parameter]:
    """``use_sim_time`` on for node ``name`` unless its parameter files or ``-p`` give it."""
    files, given = parameter_arguments(args)
    if "use_sim_time" in given or "use_sim_time" in paramfile.for_node(name, files).values:
        return []
    return [Parameter("use_sim_time", Parameter.Type.BOOL, True)]


class NodeProcess:
    """One node class as one rclpy node in this process (``ros2 run``)."""

    def __init__(self, context: Context, node_cls: type[NodeClass], args: list[str], clock_source: bool) -> None:
        init_context(context, args)
        overrides = [] if clock_source else sim_time_override(node_cls.NAME, args)
        self.node = Node(node_cls.NAME, context=context, parameter_overrides=overrides)
        self.nodes = [self.node]
        self.outbound: list[Outbound] = []
        defaults = [*node_cls.DEFAULTS]
        if clock_source:
            defaults.append(package_file("eaxle_runtime", "config/clock_source.yaml"))
        files, given = parameter_arguments(args)
        self.instance: Any = None
        try:
            params = resolve_parameters(node_cls, str(self.node.get_name()), files, given, "--ros-args -p", defaults)
            self.host = RosHost(self.node, params, clock_source=clock_source)
            self.outbound = self.host.outbound
            self.instance = node_cls(self.host)
            clock_params = self.host.parameters(ClockSourceParams, CLOCK_PREFIX) if clock_source else None
            self.clock = ClockSource(self.host, clock_params) if clock_params is not None else None
            self.host.check_consumed()
        except BaseException:
            self.close()
            self.node.destroy_node()
            raise

    def run(self, spinner: Spinner, signals: Signals) -> None:
        if self.clock is not None:
            self.clock.run(spinner, signals)
            return
        host = self.host
        sim_time = bool(self.node.get_parameter("use_sim_time").value)
        context = self.node.context
        while context.ok() and not signals.stop and host.stop_reason is None:
            now = host.clock_ns()
            host.fire_due(now)
            wait = IDLE
            if not sim_time and (next_ns := host.timers.next_time()) is not None:
                wait = min(IDLE, max(0.0, (next_ns - now) / NS))
            spinner.spin_once(wait)

    def close(self) -> None:
        if self.instance is not None:
            self.instance.close()


def flush(outbound: Sequence[Outbound], signals: Signals, logger: Any) -> None:
    """Wait until every reliable reader acknowledged what was published (bounded); log the counts."""
    deadline = time.monotonic() + ACK_TIMEOUT
    pending = [out for out in outbound if out.count]
    while pending and time.monotonic() < deadline and not signals.abandon:
        pending = [out for out in pending if not out.pub.wait_for_all_acked(Duration(seconds=ACK_SLICE))]
    counts = ", ".join(f"{out.topic}={out.count}" for out in outbound if out.count)
    if pending:
        logger.warning(f"published {counts or 'nothing'}; not acknowledged by every reader: "
                       f"{', '.join(out.topic for out in pending)}")  # fmt: skip
    else:
        logger.info(f"published {counts or 'nothing'}")


def run(make: Callable[[Context, list[str]], Process], argv: Sequence[str] | None, signals: Signals, name: str) -> int:
    """The life of a ROS process: build it, spin it until it stops or a signal, then close, flush, shut down."""
    args = list(sys.argv if argv is None else argv)
    context = Context()
    proc: Process | None = None
    spin: Spinner | None = None
    try:
        proc = make(context, args)
        spin = spinner(context, proc.nodes)
        signals.running()
        if not signals.stop:
            proc.run(spin, signals)
        return 0
    except (ParameterError, OSError) as exc:  # bad parameters, a bus that cannot open
        print(f"{name}: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ExternalShutdownException:
        return 0
    finally:
        signals.running()
        if proc is not None:
            proc.close()
            if context.ok():
                flush(proc.outbound, signals, proc.nodes[0].get_logger())
            for node in proc.nodes:
                node.destroy_node()
        if spin is not None:
            spin.shutdown()
        if context.handle is not None:
            context.try_shutdown()
