"""The embedded lockstep graph: every node in one process on a simulated clock.

Semantics, exactly:

* Timers fire in (time, registration) order (:class:`~eaxle_runtime.schedule.TimerQueue`);
  registration order is the order nodes were added and created their timers.
* A message published in a callback is delivered after that callback returns, FIFO, to every
  subscriber in subscription order, before any later timer fires; messages published by those
  subscribers join the end of the same queue. Nothing is ever re-entered.
* A message goes to the subscribers its topic has when it is published: one who subscribes later
  gets the later messages (and a latched topic's last one), as a volatile ROS 2 subscription does.
* Services are answered synchronously: the server's callback runs inside ``call_async`` and the
  response callback right after it.
* Same inputs give bit-identical outputs: no threads, no wall clock in the data path.
* A topic carries one message class (its ROS type); messages are values: a subscriber must not
  change a message it received (every subscriber gets the same object), nor its publisher once it
  is published (the recorder serializes it when it writes its chunk, up to 50 ms later).

By default the run goes as fast as it can; ``realtime=True`` paces simulated time to the wall
clock and counts overruns. A callback that raises stops the run with a :class:`CallbackError`
naming the node, the callback and the topic. ``close()`` calls every node's ``close()`` and then
finalizes the recorder, whatever happened.
"""

from __future__ import annotations

import dataclasses
import logging
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from types import FrameType, TracebackType
from typing import Any, TypeVar

from eaxle_runtime.backend import EMBEDDED, MessageBackend
from eaxle_runtime.host import RELIABLE, HostBase, Newest, NodeClass, Qos, resolve_parameters
from eaxle_runtime.msgs import MessageTypes, message_types
from eaxle_runtime.schedule import SimTimer, TimerQueue

M = TypeVar("M")
NS = 1_000_000_000


class GraphError(RuntimeError):
    """A wiring problem: a type mismatch on a topic, a missing service, a duplicate node."""


class CallbackError(RuntimeError):
    """A node's callback raised; the message names the node, the callback and the topic."""


def _qualname(fn: Callable[..., Any]) -> str:
    return str(getattr(fn, "__qualname__", repr(fn)))


def _typename(cls: type[Any]) -> str:
    name = getattr(cls, "__msgtype__", None)
    if not isinstance(name, str):
        raise GraphError(f"{cls!r} is not a message class (no __msgtype__)")
    return name


Sink = Callable[[int, Any], None]


class Deadline:
    """When a recorder's logs are due: ``due(t_ns)`` runs once a logged message is published at or after ``at``."""

    __slots__ = ("at", "due")

    def __init__(self, at: int, due: Callable[[int], None]) -> None:
        self.at = at
        self.due = due


class Log:
    """A recorder's keep of one topic: the graph appends every message published and its time, no call per message.

    After appending a message published at or after ``deadline.at`` it calls ``deadline.due(t_ns)``
    (which writes what the logs hold and sets the next deadline); the publishing callback fails if
    that raises.
    """

    __slots__ = ("deadline", "keep", "stamp")

    def __init__(self, messages: list[Any], times: list[int], deadline: Deadline) -> None:
        self.keep = messages.append
        self.stamp = times.append
        self.deadline = deadline


@dataclasses.dataclass
class Topic:
    """One topic of the graph: its type, publishers, subscribers, offered QoS and publish count.

    Its sinks (a live view) get every message published with the time, before any subscriber, in
    the order they were added (:meth:`add_sink`); its log (a recorder's, :meth:`Graph.keep_log`)
    keeps each message and its time. Its holders
    (:meth:`Graph.hold`) are set to each message as it is published, without a callback.
    """

    name: str
    msg_type: type[Any]
    typename: str
    subscribers: list[tuple[str, Callable[[Any], None]]] = dataclasses.field(default_factory=list)
    callbacks: list[Callable[[Any], None]] = dataclasses.field(default_factory=list)  # the subscribers' callbacks
    holders: list[tuple[str, Newest[Any]]] = dataclasses.field(default_factory=list)  # (node, its holder)
    publishers: list[str] = dataclasses.field(default_factory=list)
    qos: Qos = RELIABLE
    published: int = 0
    latched: deque[Any] | None = None
    sinks: tuple[Sink, ...] = ()
    sink: Sink | None = None  # every sink in one call (what a publish calls); None without sinks
    log: Log | None = None  # a recorder's keep of the messages (Graph.keep_log)

    def readers(self) -> list[str]:
        """The nodes that take the topic's messages: its subscribers', then its holders'."""
        return [node for node, _ in self.subscribers] + [node for node, _ in self.holders]

    def add_sink(self, sink: Sink) -> None:
        """Give ``sink(t_ns, msg)`` every message published from now on."""
        self._set_sinks((*self.sinks, sink))

    def remove_sink(self, sink: Sink) -> None:
        """Stop giving ``sink`` the messages (nothing if it is not a sink of the topic)."""
        self._set_sinks(tuple(s for s in self.sinks if s is not sink))

    def _set_sinks(self, sinks: tuple[Sink, ...]) -> None:
        self.sinks = sinks
        if len(sinks) <= 1:
            self.sink = sinks[0] if sinks else None
            return

        def every(t_ns: int, msg: Any) -> None:
            for sink in sinks:
                sink(t_ns, msg)

        self.sink = every


class _Publisher:
    __slots__ = ("_topic", "msg_type", "publish")

    def __init__(self, graph: Graph, topic: Topic) -> None:
        self._topic = topic
        self.msg_type = graph.backend.of(topic.msg_type)
        self.publish = graph._publisher(topic)

    def get_subscription_count(self) -> int:
        """The topic's subscribers, holders, sinks (a live view) and log (the recorder) now."""
        top = self._topic
        return len(top.callbacks) + len(top.holders) + len(top.sinks) + (top.log is not None)


class _Client:
    def __init__(self, graph: Graph, name: str, srv: type[Any], node: str) -> None:
        self._graph = graph
        self._name = name
        self._srv = srv
        self._node = node

    def call_async(self, request: Any, on_response: Callable[[Any], None]) -> None:
        on_response(self._graph._call(self._name, self._srv, request, self._node))


class _NodeLogger:
    """A node's logger: Python logging under ``eaxle.<node>``, each line stamped with simulated time."""

    def __init__(self, graph: Graph, node: str) -> None:
        self._graph = graph
        self._node = node
        self._log = logging.getLogger(f"eaxle.{node}")

    def _emit(self, level: int, msg: str) -> None:
        if self._log.isEnabledFor(level):
            self._log.log(level, "[%s] [t=%.3f] %s", self._node, self._graph.now_ns / NS, msg)

    def debug(self, msg: str) -> None:
        self._emit(logging.DEBUG, msg)

    def info(self, msg: str) -> None:
        self._emit(logging.INFO, msg)

    def warning(self, msg: str) -> None:
        self._emit(logging.WARNING, msg)

    def error(self, msg: str) -> None:
        self._emit(logging.ERROR, msg)


class EmbeddedHost(HostBase):
    """The :class:`~eaxle_runtime.host.Host` of one node in the embedded graph."""

    def __init__(self, graph: Graph, name: str, params: Any, remap: Mapping[str, str]) -> None:
        super().__init__(name, params, graph.backend)
        self._graph = graph
        self._remap = remap
        self._logger = _NodeLogger(graph, name)

    @property
    def logger(self) -> _NodeLogger:
        return self._logger

    def _resolve(self, topic: str) -> str:
        return self._graph.resolve(self._remap.get(topic, topic))

    def create_publisher(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> _Publisher:
        top = self._graph.topic(self._resolve(topic), msg_type, qos, offered=True)
        top.publishers.append(self._name)
        return _Publisher(self._graph, top)

    def create_subscription(
        self, msg_type: type[M], topic: str, callback: Callable[[M], None], qos: Qos = RELIABLE
    ) -> None:
        self._graph.subscribe(msg_type, self._resolve(topic), callback, self._name)

    def hold_newest(self, msg_type: type[M], topic: str, qos: Qos = RELIABLE) -> Newest[M]:
        return self._graph.hold(msg_type, self._resolve(topic), self._name)

    def create_timer(self, period: float, callback: Callable[[], None]) -> SimTimer:
        return self._graph.add_timer(period, callback, self._name)

    def create_service(self, srv_type: type[Any], name: str, callback: Callable[[Any, Any], Any]) -> None:
        self._graph.add_service(self._resolve(name), srv_type, callback, self._name)

    def create_client(self, srv_type: type[Any], name: str) -> _Client:
        return _Client(self._graph, self._resolve(name), srv_type, self._name)

    def now_ns(self) -> int:
        return self._graph.now_ns

    def request_stop(self, reason: str) -> None:
        self._graph.request_stop(f"{self._name}: {reason}")


@dataclasses.dataclass
class RunResult:
    """How a run ended."""

    t_end: float  # s of simulated time
    wall: float  # s
    stop_reason: str
    events: int
    published: dict[str, int]
    overruns: int = 0
    max_lag: float = 0.0  # s behind the wall clock, realtime runs only
    signal: str | None = None  # "SIGINT"/"SIGTERM" when a signal ended the run

    @property
    def rtf(self) -> float:
        """Real-time factor: simulated seconds per wall second."""
        return self.t_end / self.wall if self.wall > 0 else float("inf")


class Graph:
    """Nodes, topics, timers and services of one embedded run.

    ``types`` are the definitions of every ROS type (ros2msg text, RIHS01 hashes: what the
    recorder writes); ``backend`` the message classes the nodes build (the typed classes).
    """

    def __init__(
        self,
        param_files: Iterable[str | Path] = (),
        overrides: Mapping[str, Any] | None = None,
        remap: Mapping[str, str] | None = None,
        types: MessageTypes | None = None,
        backend: MessageBackend = EMBEDDED,
    ) -> None:
        self.types = types or message_types()
        self.backend = backend
        self.param_files = [Path(p) for p in param_files]
        self.overrides = dict(overrides or {})
        self.remap = dict(remap or {})
        self.topics: dict[str, Topic] = {}
        self.nodes: dict[str, Any] = {}
        self.hosts: dict[str, EmbeddedHost] = {}
        self.now_ns = 0
        self.timers = TimerQueue()
        # (the callbacks to call, message, topic): every subscriber's, or a latched message's new subscriber
        self._queue: deque[tuple[list[Callable[[Any], None]], Any, Topic]] = deque()
        self._busy = False
        self._services: dict[str, tuple[str, Callable[[Any, Any], Any], type[Any]]] = {}
        self._stop: str | None = None
        self._closed = False
        self._on_topic: list[Callable[[Topic], None]] = []
        self._closers: list[Callable[[], None]] = []
        self._events = 0

    # ---- wiring -------------------------------------------------------------------------------
    def resolve(self, name: str) -> str:
        """Apply the graph-wide remapping."""
        return self.remap.get(name, name)

    def topic(self, name: str, msg_type: type[Any], qos: Qos = RELIABLE, offered: bool = False) -> Topic:
        """The topic ``name``, created on first use; its type must agree everywhere."""
        typename = _typename(msg_type)
        if typename not in self.types.store.fielddefs:
            raise GraphError(f"topic {name}: unknown message type {typename!r}")
        top = self.topics.get(name)
        if top is None:
            top = Topic(name=name, msg_type=msg_type, typename=typename, qos=qos)
            if qos.durability == "transient_local":
                top.latched = deque(maxlen=qos.depth)
            self.topics[name] = top
            for hook in self._on_topic:
                hook(top)
        elif top.typename != typename:
            raise GraphError(f"topic {name} carries {top.typename}, not {typename}")
        if offered:
            top.qos = qos
            if qos.durability == "transient_local" and top.latched is None:
                top.latched = deque(maxlen=qos.depth)
        return top

    def subscribe(
        self, msg_type: type[M], name: str, callback: Callable[[M], None], node: str = "<graph>"
    ) -> None:
        """Deliver every message of ``name`` to ``callback`` (latched ones at once)."""
        top = self.topic(name, msg_type)
        top.subscribers.append((node, callback))
        top.callbacks.append(callback)
        for msg in top.latched or ():
            self._queue.append(([callback], msg, top))  # delivered with the next messages, never re-entrantly

    def hold(self, msg_type: type[M], name: str, node: str = "<graph>") -> Newest[M]:
        """The newest message of ``name`` and its publish time, set as each is published (a latched one at once)."""
        top = self.topic(name, msg_type)
        newest: Newest[M] = Newest()
        if top.latched:
            newest.message, newest.received = top.latched[-1], self.now_ns
        top.holders.append((node, newest))
        return newest

    def keep_log(self, top: Topic, log: Log | None) -> None:
        """Have ``log`` keep every message of ``top`` published from now on (None: stop); one log per topic."""
        if log is not None and top.log is not None:
            raise GraphError(f"topic {top.name} is already recorded")
        top.log = log

    def on_topic(self, hook: Callable[[Topic], None]) -> None:
        """Call ``hook`` for every topic, existing and future (the recorder uses it)."""
        self._on_topic.append(hook)
        for top in list(self.topics.values()):
            hook(top)

    def instrument(self, wrap: Callable[[str, Callable[..., Any]], Callable[..., Any]]) -> None:
        """Replace every subscription and timer callback ``cb`` of node ``n`` by ``wrap(n, cb)`` (profiling)."""
        for top in self.topics.values():
            top.subscribers = [(node, wrap(node, cb)) for node, cb in top.subscribers]
            top.callbacks[:] = [cb for _, cb in top.subscribers]  # in place: the publishers hold the list
        for timer in self.timers.timers():
            timer.callback = wrap(timer.owner, timer.callback)

    def at_close(self, fn: Callable[[], None]) -> None:
        """Run ``fn`` when the graph closes, after every node's close() (recorder finalization)."""
        self._closers.append(fn)

    def add_timer(self, period: float, callback: Callable[[], None], node: str = "<graph>") -> SimTimer:
        """A timer firing every ``period`` s of simulated time, first at now + period."""
        try:
            return self.timers.add(self.now_ns, period, callback, node)
        except ValueError as exc:
            raise GraphError(str(exc)) from None

    def add_service(self, name: str, srv: type[Any], callback: Callable[[Any, Any], Any], node: str) -> None:
        """Register the server of ``name``."""
        if name in self._services:
            raise GraphError(f"service {name} is already served by {self._services[name][0]}")
        typename = getattr(srv, "__srvtype__", None)
        if typename is None or f"{typename}_Request" not in self.types.store.fielddefs:
            raise GraphError(f"service {name}: {srv!r} is not a known service class")
        self._services[name] = (node, callback, srv)

    def services(self) -> dict[str, tuple[str, str]]:
        """Every service: name → (serving node, ROS type)."""
        return {name: (node, str(srv.__srvtype__)) for name, (node, _, srv) in self._services.items()}

    def _call(self, name: str, srv: type[Any], request: Any, caller: str) -> Any:
        try:
            node, callback, served = self._services[name]
        except KeyError:
            raise GraphError(f"{caller}: no server for service {name}") from None
        if served.__srvtype__ != srv.__srvtype__:
            raise GraphError(f"{caller}: service {name} is {served.__srvtype__}, not {srv.__srvtype__}")
        response = self.backend.of(served).Response()
        try:
            return callback(request, response)
        except Exception as exc:
            raise CallbackError(f"node {node!r}, service callback {_qualname(callback)} on {name}: {exc}") from exc

    def add(self, node_cls: type[NodeClass], name: str | None = None, remap: Mapping[str, str] | None = None) -> Any:
        """Construct ``node_cls`` with its host; parameters from its DEFAULTS, the run's files, overrides."""
        name = name or node_cls.NAME
        if name in self.nodes:
            raise GraphError(f"a node named {name!r} is already in the graph")
        prefix = f"{name}."
        own = {k[len(prefix) :]: v for k, v in self.overrides.items() if k.startswith(prefix)}
        host = EmbeddedHost(self, name, resolve_parameters(node_cls, name, self.param_files, own), remap or {})
        node = node_cls(host)
        host.check_consumed()
        self.nodes[name] = node
        self.hosts[name] = host
        return node

    # ---- messages -----------------------------------------------------------------------------
    def _publish(self, top: Topic, msg: Any) -> None:
        self._publisher(top)(msg)

    def _publisher(self, top: Topic) -> Callable[[Any], None]:
        """``publish(msg)`` on ``top``: count, sink, log, hold, latch, queue if subscribed; deliver unless busy."""
        append = self._queue.append
        callbacks, holders = top.callbacks, top.holders

        def publish(msg: Any) -> None:
            top.published += 1
            now = self.now_ns
            if top.sink is not None:
                top.sink(now, msg)
            log = top.log
            if log is not None:
                log.keep(msg)
                log.stamp(now)
                if now >= log.deadline.at:
                    log.deadline.due(now)
            for _, newest in holders:
                newest.message = msg
                newest.received = now
            if top.latched is not None:
                top.latched.append(msg)
            if callbacks:  # nobody subscribed now: nothing to deliver (a later subscriber gets later messages)
                append((callbacks, msg, top))
                if not self._busy:
                    self._drain()

        return publish

    def _drain(self) -> None:
        queue = self._queue
        self._busy = True
        callback: Callable[[Any], None] | None = None
        top: Topic | None = None
        try:
            while queue:
                callbacks, msg, top = queue.popleft()
                for callback in callbacks:
                    callback(msg)
        except Exception as exc:
            assert top is not None and callback is not None
            node = next((n for n, cb in top.subscribers if cb is callback), "<graph>")
            raise CallbackError(
                f"node {node!r}, callback {_qualname(callback)} on topic {top.name}: {type(exc).__name__}: {exc}"
            ) from exc
        finally:
            self._busy = False

    def publish(self, topic: str, msg: Any) -> None:
        """Inject ``msg`` on ``topic`` at the current time (tests, tools)."""
        self._publish(self.topic(self.resolve(topic), type(msg)), msg)

    def collect(self, topic: str, msg_type: type[Any] | None = None) -> list[Any]:
        """A list that fills with every message of ``topic`` from now on."""
        out: list[Any] = []
        name = self.resolve(topic)
        if msg_type is None:
            if name not in self.topics:
                raise GraphError(f"collect({topic!r}): the topic does not exist yet; give its type")
            msg_type = self.topics[name].msg_type
        self.subscribe(msg_type, name, out.append, "<collect>")
        return out
    # ---- running ------------------------------------------------------------------------------
    def stopping(self) -> bool:
        """True once a stop was requested (by a node, a signal or the end time)."""
        return self._stop is not None

    def request_stop(self, reason: str) -> None:
        """End the run once the current instant's events are done."""
        if self._stop is None:
            self._stop = reason

    def run(
        self,
        until: float | None = None,
        realtime: bool = False,
        progress: Callable[[float, float], None] | None = None,
        progress_every: float = 0.2,
        handle_signals: bool = True,
    ) -> RunResult:
        """Run until ``until`` s of simulated time, a node's stop request, a signal or no more timers.

        ``progress(t_sim, t_wall)`` is called every ``progress_every`` wall seconds. SIGINT and
        SIGTERM end the run cleanly (the caller then closes the graph, which finalizes the bag).
        """
        end_ns = None if until is None else round(until * NS)
        self._stop = None
        self._signal: str | None = None
        t_start = self.now_ns
        wall0 = time.perf_counter()
        next_report = wall0 + progress_every
        overruns = 0
        max_lag = 0.0
        timers = self.timers
        queue = self._queue
        events = 0
        with self._signals(handle_signals):
            # a stop ends the run once the current instant is complete: nothing later is due
            while (due := timers.pop_due(self.now_ns if self._stop is not None else end_ns)) is not None:
                t, timer = due
                if t != self.now_ns:
                    if realtime:
                        lag = self._pace(t - t_start, wall0)
                        if lag > 1e-3:
                            overruns += 1
                        max_lag = max(max_lag, lag)
                    self.now_ns = t
                events += 1
                self._busy = True
                try:
                    timer.callback()
                except Exception as exc:
                    raise CallbackError(
                        f"node {timer.owner!r}, timer callback {_qualname(timer.callback)}: {type(exc).__name__}: {exc}"
                    ) from exc
                finally:
                    self._busy = False
                if queue:
                    self._drain()
                if progress is not None and events & 255 == 0:
                    now = time.perf_counter()
                    if now >= next_report:
                        progress(self.now_ns / NS, now - wall0)
                        next_report = now + progress_every
        if self._stop is None:
            if end_ns is not None and timers.next_time() is not None:
                self.now_ns = end_ns  # the next timer lies beyond the end
                self._stop = f"reached t = {until:g} s"
            else:
                self._stop = "no timers left"
        self._events += events
        wall = time.perf_counter() - wall0
        if progress is not None:
            progress(self.now_ns / NS, wall)
        return RunResult(
            t_end=(self.now_ns - t_start) / NS,
            wall=wall,
            stop_reason=self._stop,
            events=events,
            published={name: top.published for name, top in self.topics.items()},
            overruns=overruns,
            max_lag=max_lag,
            signal=self._signal,
        )

    @staticmethod
    def _pace(sim_elapsed_ns: int, wall0: float) -> float:
        """Sleep until the wall clock reaches the simulated time; return how late it already was."""
        target = wall0 + sim_elapsed_ns / NS
        delay = target - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
            return 0.0
        return -delay

    @contextmanager
    def _signals(self, enabled: bool) -> Iterator[None]:
        """Turn SIGINT/SIGTERM into a clean stop for the duration of a run (main thread only)."""
        if not enabled or threading.current_thread() is not threading.main_thread():
            yield
            return

        def handler(signum: int, frame: FrameType | None) -> None:
            self._signal = signal.Signals(signum).name
            self.request_stop(f"received {self._signal}")

        previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            yield
        finally:
            for s, h in previous.items():
                signal.signal(s, h)

    # ---- closing ------------------------------------------------------------------------------
    def close(self) -> None:
        """Close every node (in reverse order), then run the close hooks (the recorder). Idempotent."""
        if self._closed:
            return
        self._closed = True
        errors: list[BaseException] = []
        for name, node in reversed(list(self.nodes.items())):
            try:
                node.close()
            except Exception as exc:
                errors.append(CallbackError(f"node {name!r}, close(): {type(exc).__name__}: {exc}"))
        for fn in self._closers:
            try:
                fn()
            except Exception as exc:
                errors.append(exc)
        if errors:
            raise errors[0]

    def __enter__(self) -> Graph:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        if exc is None:
            self.close()
            return
        try:
            self.close()
        except Exception as close_exc:
            logging.getLogger("eaxle").error("while closing after an error: %s", close_exc)
