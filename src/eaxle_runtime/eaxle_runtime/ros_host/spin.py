"""What runs the rclpy callbacks of a process: rclpy's EventsExecutor where rclpy has it, else a lean loop.

rclpy's ``SingleThreadedExecutor`` builds a new wait set, a timeout timer and a task (a coroutine)
for every callback: on this project's machine ≈ 170 µs of CPU per message taken, so three 1 kHz
inputs cost a core half its time. Where ``rclpy.experimental.EventsExecutor`` exists (rclpy from
Jazzy's later releases on) it is used as it is. Elsewhere :class:`LeanSpinner` waits on the process's
subscriptions and guard conditions alone and, after each wait, takes the ready subscriptions'
messages in turns (one of each per round, until they are drained) and calls the callbacks
directly: the same ``take_message`` and callback rclpy's executors call, ≈ 5× less CPU, and one
wait for a backlog. The rest (services such as the parameter services, clients, timers, QoS
events: with three nodes in a process some sixty entities, whose waiting cost more than the step's
messages) sits in a second wait set polled every ``POLL_PERIOD`` (and whenever a guard condition
fires); what is ready there is handed to a ``SingleThreadedExecutor`` of the same nodes, as rclpy
would run it, so a parameter service answers within ``POLL_PERIOD``.

The lean loop uses rclpy's own wait-set binding (``rclpy.impl.implementation_singleton``, what
rclpy's executors use); where that binding differs, :func:`spinner` falls back to the
``SingleThreadedExecutor`` for everything. Only the ``eaxle_runtime.ros_host`` package imports rclpy.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any, Protocol

from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.subscription import Subscription

NS = 1_000_000_000
#: rounds over the ready subscriptions per wait (one message of each per round) before services,
#: timers and the rest get their turn
DRAIN_ROUNDS = 100
#: s between polls of what the fallback runs (parameter services, QoS events): they answer within it
POLL_PERIOD = 0.01


class Spinner(Protocol):
    """What the hosts' loops need of an executor."""

    def spin_once(self, timeout_sec: float) -> None:
        """Wait up to ``timeout_sec`` for work, then run what is ready."""

    def shutdown(self) -> None:
        """Release the executor (before the context is shut down)."""


class LeanSpinner:
    """One wait set over ``nodes``; ready subscriptions run directly, everything else through rclpy."""

    def __init__(self, context: Context, nodes: Sequence[Node]) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation

        self._rclpy = rclpy_implementation
        self._context = context
        self._nodes = list(nodes)
        self._fallback = SingleThreadedExecutor(context=context)
        for node in self._nodes:
            self._fallback.add_node(node)
        self._key: tuple[int, ...] = ()
        self._wait_set: Any = None  # subscriptions and guard conditions: what a step waits for
        self._polled: Any = None  # the rest, polled every POLL_PERIOD
        self._next_poll = 0.0
        self._subs: dict[int, Subscription] = {}
        self._order: list[Any] = []  # subscription handles, in creation order
        self._others: list[Any] = []  # (kind, handle) of what the fallback runs
        self._guards: dict[int, Any] = {}
        self._waitables: list[Any] = []
        self._rebuild()  # here, so that another rclpy's internals fail now, not in the loop

    def _entities(self) -> tuple[int, ...]:
        """A key that changes when an entity is created or destroyed."""
        return tuple(
            len(list(getattr(node, kind)))
            for node in self._nodes
            for kind in ("subscriptions", "services", "clients", "timers", "guards", "waitables")
        )

    def _rebuild(self) -> None:
        nodes = self._nodes
        subs = [s for n in nodes for s in n.subscriptions]
        services = [s.handle for n in nodes for s in n.services]
        clients = [c.handle for n in nodes for c in n.clients]
        timers = [t.handle for n in nodes for t in n.timers]
        guards = [g for n in nodes for g in n.guards]
        self._waitables = [w for n in nodes for w in n.waitables]
        extra = [w.get_num_entities() for w in self._waitables]
        for ws in (self._wait_set, self._polled):
            if ws is not None:
                ws.destroy_when_not_in_use()
        self._wait_set = self._rclpy.WaitSet(len(subs), len(guards), 0, 0, 0, 0, self._context.handle)
        self._polled = self._rclpy.WaitSet(
            sum(e.num_subscriptions for e in extra),
            sum(e.num_guard_conditions for e in extra),
            len(timers) + sum(e.num_timers for e in extra),
            len(clients) + sum(e.num_clients for e in extra),
            len(services) + sum(e.num_services for e in extra),
            sum(e.num_events for e in extra),
            self._context.handle,
        )
        self._subs = {s.handle.pointer: s for s in subs}
        self._order = [s.handle for s in subs]
        self._others = [("service", h) for h in services] + [("client", h) for h in clients]
        self._others += [("timer", h) for h in timers]
        self._guards = {g.handle.pointer: g for g in guards}
        self._key = self._entities()

    def spin_once(self, timeout_sec: float) -> None:
        if self._entities() != self._key:
            self._rebuild()
        if not self._order and not self._guards:  # nothing to take: wait on the rest
            if self._others_ready(timeout_sec):
                self._fallback.spin_once(timeout_sec=0.0)
            return
        ws = self._wait_set
        ws.clear_entities()
        for handle in self._order:
            ws.add_subscription(handle)
        for guard in self._guards.values():
            ws.add_guard_condition(guard.handle)
        ws.wait(max(0, int(min(timeout_sec, POLL_PERIOD) * NS)))
        ready = [sub for pointer in ws.get_ready_entities("subscription") if (sub := self._subs.get(pointer))]
        rounds = 0
        while ready and rounds < DRAIN_ROUNDS:  # one message of each in turn: the topics of a step stay together
            ready = [sub for sub in ready if self._take(sub)]
            rounds += 1
        guard_ready = self._guards_ready(ws)
        now = time.monotonic()
        if guard_ready or now >= self._next_poll:
            self._next_poll = now + POLL_PERIOD
            if guard_ready or self._others_ready():
                self._fallback.spin_once(timeout_sec=0.0)

    @staticmethod
    def _take(sub: Subscription) -> bool:
        """Take one message of ``sub`` and run its callback; False when there was none."""
        with sub.handle:
            taken = sub.handle.take_message(sub.msg_type, sub.raw)
        if taken is None:
            return False
        if sub._callback_type is Subscription.CallbackType.MessageOnly:
            sub.callback(taken[0])
        else:
            sub.callback(*taken)
        return True

    def _guards_ready(self, ws: Any) -> bool:
        """True when a guard condition fired (re-armed: the wait consumed it, the fallback's must see it)."""
        ready = False
        for pointer in ws.get_ready_entities("guard_condition"):
            guard = self._guards.get(pointer)
            if guard is not None:
                guard.trigger()
                ready = True
        return ready

    def _others_ready(self, timeout_sec: float = 0.0) -> bool:
        """Wait up to ``timeout_sec`` for what the fallback runs (services, clients, timers, QoS events).

        True when something is ready.
        """
        if not self._others and not self._waitables:
            time.sleep(timeout_sec)
            return False
        ws = self._polled
        ws.clear_entities()
        for kind, handle in self._others:
            getattr(ws, f"add_{kind}")(handle)
        for waitable in self._waitables:
            waitable.add_to_wait_set(ws)
        ws.wait(max(0, int(timeout_sec * NS)))
        if any(ws.get_ready_entities(kind) for kind in ("service", "client", "timer")):
            return True
        return any(w.is_ready(ws) for w in self._waitables)

    def shutdown(self) -> None:
        for ws in (self._wait_set, self._polled):
            if ws is not None:
                ws.destroy_when_not_in_use()
        self._wait_set = self._polled = None
        self._fallback.shutdown()


def _executor(cls: Any, context: Context, nodes: Sequence[Node]) -> Spinner:
    """An rclpy executor of class ``cls`` running ``nodes``."""
    executor: Any = cls(context=context)
    for node in nodes:
        executor.add_node(node)
    spin: Spinner = executor
    return spin


def spinner(context: Context, nodes: Sequence[Node]) -> Spinner:
    """The fastest executor this rclpy offers for ``nodes``: EventsExecutor, the lean loop, or rclpy's own."""
    try:
        from rclpy.experimental import EventsExecutor  # type: ignore[import-not-found,unused-ignore]
    except ImportError:
        pass
    else:
        return _executor(EventsExecutor, context, nodes)
    try:
        return LeanSpinner(context, nodes)
    except (ImportError, AttributeError):  # another rclpy's internals
        return _executor(SingleThreadedExecutor, context, nodes)
