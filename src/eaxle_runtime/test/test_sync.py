"""The synchronizers keep the semantics written at the top of eaxle_runtime/sync.py."""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_runtime.graph import Graph
from eaxle_runtime.host import LATCHED, Host
from eaxle_runtime.interface import TopicSpec
from eaxle_runtime.messages import Frame, Header, Time
from eaxle_runtime.sync import ApproximateTime, ExactTime, Latest, stamp_ns

MS = 1_000_000
KEY = TopicSpec("/key", Frame, ("test",), 0.0, "the key stream")
A = TopicSpec("/a", Frame, ("test",), 0.0, "another input")
B = TopicSpec("/b", Frame, ("test",), 0.0, "another input")
Call = tuple[int, tuple[int, int] | None, tuple[int, int] | None]


def frame(t_ns: int, tag: int) -> Frame:
    sec, nanosec = divmod(t_ns, 1_000_000_000)
    return Frame(header=Header(stamp=Time(sec=sec, nanosec=nanosec)), id=tag)


def label(msg: Frame | None) -> tuple[int, int] | None:
    return None if msg is None else (stamp_ns(msg), msg.id)


class Synced:
    """Records every callback of a synchronizer over /key, /a, /b."""

    NAME: ClassVar[str] = "synced"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()
    SLOP: ClassVar[float | None] = None  # None: exact time

    def __init__(self, host: Host) -> None:
        self.calls: list[Call] = []
        if self.SLOP is None:
            ExactTime(host, KEY, (A, B), self.on_set, queue_size=1000)
        else:
            ApproximateTime(host, KEY, (A, B), self.on_set, slop=self.SLOP, queue_size=1000)

    def on_set(self, key: Frame, a: Frame | None, b: Frame | None) -> None:
        self.calls.append((stamp_ns(key), label(a), label(b)))

    def close(self) -> None:
        pass


class SyncedApprox(Synced):
    NAME: ClassVar[str] = "synced_approx"
    SLOP: ClassVar[float | None] = 0.0004


class NegativeSlop(Synced):
    NAME: ClassVar[str] = "negative_slop"
    SLOP: ClassVar[float | None] = -0.001


def feed(node_cls: type[Synced], arrivals: list[tuple[str, Frame]]) -> list[Call]:
    with Graph() as g:
        node: Synced = g.add(node_cls)
        for topic, msg in arrivals:
            g.publish(topic, msg)
    return node.calls


# a step: which of /a and /b deliver their message of the step, and the order of the step's messages
steps = st.lists(
    st.tuples(st.booleans(), st.booleans(), st.permutations(["/key", "/a", "/b"])), min_size=1, max_size=12
)


def arrivals(plan: list[tuple[bool, bool, list[str]]], canonical: bool) -> list[tuple[str, Frame]]:
    out = []
    for k, (has_a, has_b, order) in enumerate(plan, start=1):
        present = {"/key": True, "/a": has_a, "/b": has_b}
        for topic in ["/a", "/b", "/key"] if canonical else order:
            if present[topic]:
                out.append((topic, frame(k * MS, k * 10 + ["/key", "/a", "/b"].index(topic))))
    return out


@settings(max_examples=200)
@given(steps)
def test_any_arrival_order_within_a_step_gives_the_same_callbacks(plan: list[tuple[bool, bool, list[str]]]) -> None:
    expected = feed(Synced, arrivals(plan, canonical=True))
    assert feed(Synced, arrivals(plan, canonical=False)) == expected
    # one callback per key message, in order, each with its exact partners or the newest older ones
    complete = len(plan)
    if not (plan[-1][0] and plan[-1][1]):
        complete -= 1  # the last step waits for a message that never comes (no later key releases it)
    assert [c[0] for c in expected] == [k * MS for k in range(1, complete + 1)]
    last_a: tuple[int, int] | None = None
    last_b: tuple[int, int] | None = None
    for (has_a, has_b, _), (t, a, b) in zip(plan, expected, strict=False):
        k = t // MS
        want_a = (t, k * 10 + 1) if has_a else last_a
        want_b = (t, k * 10 + 2) if has_b else last_b
        assert (a, b) == (want_a, want_b)
        last_a, last_b = want_a, want_b


def test_a_missing_stream_holds_a_step_only_until_the_next_key_message() -> None:
    calls = feed(Synced, [("/a", frame(MS, 11)), ("/key", frame(MS, 10)), ("/a", frame(2 * MS, 21)),
                          ("/key", frame(2 * MS, 20))])  # fmt: skip
    # /b never delivers: the step at 1 ms is held until the key at 2 ms releases it; the 2 ms step waits
    assert calls == [(MS, (MS, 11), None)]


def test_a_late_partner_releases_the_step_on_arrival() -> None:
    with Graph() as g:
        node = g.add(Synced)
        g.publish("/key", frame(MS, 10))
        g.publish("/b", frame(MS, 12))
        assert node.calls == []
        g.publish("/a", frame(MS, 11))
        assert node.calls == [(MS, (MS, 11), (MS, 12))]


def test_approximate_time_takes_the_nearest_within_the_slop() -> None:
    calls = feed(SyncedApprox, [
        ("/a", frame(MS - 300_000, 1)), ("/a", frame(MS + 100_000, 2)),  # +0.1 ms is nearer
        ("/b", frame(MS - 500_000, 3)), ("/b", frame(MS + 450_000, 4)),  # both outside ±0.4 ms: the older one held
        ("/key", frame(MS, 10)),
    ])  # fmt: skip
    assert calls == [(MS, (MS + 100_000, 2), (MS - 500_000, 3))]
    with Graph() as g, pytest.raises(ValueError, match="must not be negative"):
        g.add(NegativeSlop)


class Sampler:
    NAME: ClassVar[str] = "sampler"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.latest = Latest(host, (A, B))

    def close(self) -> None:
        pass


def test_latest_holds_the_newest_message_and_its_age() -> None:
    with Graph() as g:
        node: Any = g.add(Sampler)
        assert node.latest.messages == [None, None] and node.latest.age(0) == float("inf")
        g.publish("/a", frame(0, 1))
        g.now_ns = 2 * MS
        g.publish("/b", frame(0, 2))
        g.publish("/b", frame(0, 3))
        assert [m.id for m in node.latest.messages] == [1, 3]
        assert node.latest.age(5 * MS) == pytest.approx(0.005)


def test_held_topics_count_as_read_and_a_latched_message_is_held_at_once() -> None:
    """A holder is a reader of its topic (the graph tools, the publisher's count) and gets a latched message."""
    latched = TopicSpec("/latched", Frame, ("test",), 0.0, "a latched input", LATCHED)
    with Graph() as g:
        g.topic(latched.name, Frame, latched.qos, offered=True)
        g.publish(latched.name, frame(0, 7))
        g.now_ns = MS

        class Late:
            NAME: ClassVar[str] = "late"
            DEFAULTS: ClassVar[tuple[Path, ...]] = ()

            def __init__(self, host: Host) -> None:
                self.latest = Latest(host, (latched, A))

            def close(self) -> None:
                pass

        node: Any = g.add(Late)
        assert node.latest.messages[0].id == 7 and node.latest.messages[1] is None
        assert g.topics[latched.name].readers() == ["late"] and g.topics[A.name].readers() == ["late"]
        publisher = g.hosts["late"].create_publisher(Frame, A.name)
        assert publisher.get_subscription_count() == 1
        g.publish(A.name, frame(MS, 8))
        messages = node.latest.messages
        assert messages[1].id == 8 and node.latest.age(3 * MS) == pytest.approx(0.002)
