"""Time synchronizers for a node's stamped inputs, after ROS 2's message_filters.

A synchronizer subscribes to one *key* topic and some *other* topics, all of stamped messages
(``header.stamp``), and calls ``callback(key_msg, *other_msgs)`` once per key message. The
semantics, exactly (``t``: the key message's stamp; ``slop``: 0 for :class:`ExactTime`):

* **Match.** Input *i*'s match for the key message is the message it delivered whose stamp is
  within ``[t − slop, t + slop]`` and nearest to ``t`` (the earlier one on a tie). For
  :class:`ExactTime` that is the message stamped exactly ``t``.
* **Release.** The key message is released as soon as every other input has delivered a message
  stamped at or after ``t`` (each input's stamps increase, so no better match can come), and then
  passed with every input's match.
* **A missing stream holds a step only until the next key message.** A key message not yet
  released when the next key message arrives is released first, with each input's match, or where
  an input has none, its newest message stamped before ``t − slop`` (what a sample-and-hold reader
  would see), or ``None`` if it never delivered one.
* **Order.** Callbacks come in key-message order, one per key message. Whatever order the messages
  of one instant arrive in (a multi-process run), the callbacks are the same, because matches are
  chosen by stamp alone; in the embedded graph, whose FIFO delivery gives every input of an
  instant before the plant's last message, the key message is released on arrival.
* Each input keeps at most ``queue_size`` messages (the newest); older ones cannot match any more.

Unlike message_filters, a set is never dropped: the key topic drives the node, and its rate is
kept even while another stream is late or gone (the node sees the old value, or ``None``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

from eaxle_runtime.host import Host
from eaxle_runtime.interface import TopicSpec

NS = 1_000_000_000


def stamp_ns(msg: Any) -> int:
    """A stamped message's ``header.stamp``, ns."""
    stamp = msg.header.stamp
    return stamp.sec * NS + stamp.nanosec  # type: ignore[no-any-return]


class ApproximateTime:
    """``callback(key_msg, *others)`` with the other inputs' messages nearest the key's stamp within ``slop`` s."""

    def __init__(
        self,
        host: Host,
        key: TopicSpec[Any],
        others: Sequence[TopicSpec[Any]],
        callback: Callable[..., None],
        slop: float,
        queue_size: int = 10,
    ) -> None:
        if slop < 0.0:
            raise ValueError(f"slop {slop!r} s must not be negative")
        self._callback = callback
        self._slop = round(slop * NS)
        self._queues: list[deque[tuple[int, Any]]] = [deque(maxlen=queue_size) for _ in others]
        self._pending: tuple[int, Any] | None = None
        for queue, spec in zip(self._queues, others, strict=True):
            spec.subscribe(host, self._receiver(queue))
        key.subscribe(host, self._on_key)

    def _receiver(self, queue: deque[tuple[int, Any]]) -> Callable[[Any], None]:
        append = queue.append

        def receive(msg: Any) -> None:
            append((stamp_ns(msg), msg))
            if self._pending is not None:
                self._release_if_complete()

        return receive

    def _on_key(self, msg: Any) -> None:
        if self._pending is not None:
            self._release()
        t = stamp_ns(msg)
        queues = self._queues
        for queue in queues:
            if not queue or queue[-1][0] < t:
                self._pending = (t, msg)  # released when the others reach t, or at the next key message
                return
        match = self._match
        self._callback(msg, *[match(queue, t) for queue in queues])  # complete on arrival (the embedded graph)

    def _release_if_complete(self) -> None:
        t = self._pending[0]  # type: ignore[index]
        for queue in self._queues:
            if not queue or queue[-1][0] < t:
                return
        self._release()

    def _release(self) -> None:
        pending = self._pending
        assert pending is not None
        self._pending = None
        t, key = pending
        match = self._match
        self._callback(key, *[match(queue, t) for queue in self._queues])

    def _match(self, queue: deque[tuple[int, Any]], t: int) -> Any:
        """The input's match for stamp ``t`` (else its newest before the window, else None); older ones dropped."""
        newest = queue[-1] if queue else None
        if newest is not None and newest[0] == t:  # the usual case: the newest is stamped t, nothing can be nearer
            return newest[1]  # (the older ones left are farther from every later key message: never chosen)
        slop = self._slop
        best: tuple[int, Any] | None = None
        held: tuple[int, Any] | None = None
        for entry in queue:
            gap = entry[0] - t
            if gap < -slop:
                held = entry
            elif gap <= slop and (best is None or abs(gap) < abs(best[0] - t)):
                best = entry
        chosen = best or held
        if chosen is None:
            return None
        while queue[0] is not chosen:  # nothing older can match a later key message
            queue.popleft()
        return chosen[1]


class ExactTime(ApproximateTime):
    """``callback(key_msg, *others)`` with the other inputs' messages of the key's exact stamp (a slop of 0)."""

    def __init__(self, host: Host, key: TopicSpec[Any], others: Sequence[TopicSpec[Any]],
                 callback: Callable[..., None], queue_size: int = 10) -> None:  # fmt: skip
        super().__init__(host, key, others, callback, 0.0, queue_size)


class Latest:
    """The newest message of each topic and when it arrived: a sample-and-hold reader for a periodic node.

    ``messages[i]`` is topic *i*'s newest message (None before the first), :meth:`age` the age of
    the oldest of them on the host's clock (infinite while one has never arrived). The host keeps
    them (:meth:`~eaxle_runtime.host.Host.hold_newest`).
    """

    def __init__(self, host: Host, topics: Sequence[TopicSpec[Any]]) -> None:
        self._held = [spec.hold(host) for spec in topics]

    @property
    def messages(self) -> list[Any]:
        """Each topic's newest message (None before the first)."""
        return [held.message for held in self._held]

    def age(self, now_ns: int) -> float:
        """Seconds since the oldest of the newest messages arrived (inf while a topic never delivered)."""
        return max(math.inf if h.received is None else (now_ns - h.received) * 1e-9 for h in self._held)
