"""Embedded lockstep graph: the semantics written at the top of eaxle_runtime/graph.py, exactly."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from eaxle_params.schema import ParameterError
from eaxle_runtime.graph import CallbackError, Graph, GraphError
from eaxle_runtime.messages import Clock, Header, SetMode, Time

from .nodes import BadClose, Echo, Failing, Server, Stopper, Ticker


def stamp(msg: Any) -> int:
    return int(msg.clock.sec) * 1_000_000_000 + int(msg.clock.nanosec)


def test_timers_fire_in_time_then_registration_order() -> None:
    with Graph(overrides={"slow.period": 0.003, "slow.topic": "/s"}) as g:
        fast = g.add(Ticker)  # 2 ms
        slow = g.add(Ticker, name="slow")  # 3 ms
        order: list[tuple[int, str]] = []
        fast.log = slow.log = order
        g.run(until=0.012)
    ms = [(t // 1_000_000, n) for t, n in order]
    assert ms == [(2, "ticker"), (3, "slow"), (4, "ticker"), (6, "ticker"), (6, "slow"), (8, "ticker"),
                  (9, "slow"), (10, "ticker"), (12, "ticker"), (12, "slow")]  # fmt: skip


def test_fifo_delivery_before_time_advances() -> None:
    with Graph(overrides={"ticker.count": 2}) as g:
        g.add(Ticker)
        g.add(Echo)
        seen: list[tuple[str, int, int]] = []
        g.subscribe(Clock, "/a", lambda m: seen.append(("a", stamp(m), g.now_ns)))
        g.subscribe(Clock, "/b", lambda m: seen.append(("b", stamp(m), g.now_ns)))
        g.run(until=0.004)
    # each tick: both /a messages, then the echoes, all at the tick's time
    assert seen == [(k, t, t) for t in (2_000_000, 4_000_000) for k in ("a", "a", "b", "b")]


def test_a_message_reaches_the_subscribers_of_when_it_was_published() -> None:
    with Graph() as g:
        got: list[int] = []

        def publish_then_subscribe(_: Clock) -> None:  # both before /v's message is delivered
            g.publish("/v", Clock(clock=Time(sec=1)))
            g.subscribe(Clock, "/v", lambda m: got.append(stamp(m)), "<late>")

        g.subscribe(Clock, "/t", publish_then_subscribe, "<test>")
        g.publish("/t", Clock())
        g.publish("/v", Clock(clock=Time(sec=2)))
    assert got == [2_000_000_000]


def run_once() -> list[tuple[str, int]]:
    with Graph(overrides={"ticker.count": 3}) as g:
        g.add(Ticker)
        g.add(Echo)
        out = g.collect("/b")
        g.run(until=0.05)
    return [(type(m).__name__, stamp(m)) for m in out]


def test_same_inputs_same_outputs() -> None:
    first = run_once()
    assert len(first) == 25 * 3
    assert first == run_once()


def test_sinks_get_every_message_with_its_time_in_the_order_added() -> None:
    with Graph() as g:
        g.add(Ticker)  # /a every 2 ms
        got: list[tuple[str, int, int]] = []
        first = lambda t_ns, msg: got.append(("first", t_ns, stamp(msg)))  # noqa: E731
        second = lambda t_ns, msg: got.append(("second", t_ns, stamp(msg)))  # noqa: E731
        top = g.topics["/a"]
        top.add_sink(first)
        top.add_sink(second)
        g.run(until=0.004)
        top.remove_sink(first)
        g.run(until=0.006)
    ms = 1_000_000
    assert got == [("first", 2 * ms, 2 * ms), ("second", 2 * ms, 2 * ms), ("first", 4 * ms, 4 * ms),
                   ("second", 4 * ms, 4 * ms), ("second", 6 * ms, 6 * ms)]  # fmt: skip
    top.remove_sink(second)
    assert top.sink is None and top.sinks == ()


def test_callback_error_names_node_callback_and_topic() -> None:
    with Graph() as g:
        g.add(Ticker)
        g.add(Failing)
        with pytest.raises(CallbackError) as err:
            g.run(until=1.0)
    text = str(err.value)
    assert "node 'failing'" in text
    assert "Failing.on_a" in text
    assert "topic /a" in text
    assert "bad input" in text
    assert g.now_ns == 2_000_000  # stopped at the first delivery


def test_close_runs_every_node_and_reports() -> None:
    g = Graph()
    ticker = g.add(Ticker)
    g.add(BadClose)
    with pytest.raises(CallbackError, match="node 'bad_close', close"):
        g.close()
    assert ticker.closed


def test_services_are_synchronous_and_latched_topics_reach_late_subscribers() -> None:
    with Graph() as g:
        g.add(Server)
        client_answers: list[Any] = []
        client = g.hosts["server"].create_client(SetMode, "/set_mode")
        req = SetMode.Request(mode=2, clutch=1)
        client.call_async(req, client_answers.append)
        assert [a.accepted for a in client_answers] == [True]
        client.call_async(SetMode.Request(mode=2), client_answers.append)
        assert client_answers[-1].reason == "2A needs C1 or C2"
        late = g.collect("/announce")
        g.add(Ticker)
        g.run(until=0.002)
        assert [stamp(m) for m in late] == [42]
        with pytest.raises(GraphError, match="no server for service /nope"):
            g.hosts["server"].create_client(SetMode, "/nope").call_async(req, print)


def test_stop_request_finishes_the_instant() -> None:
    with Graph(overrides={"ticker.period": 0.001}) as g:
        g.add(Stopper)
        ticker = g.add(Ticker)  # registered after the stopper: still fires at 5 ms
        result = g.run(until=1.0)
    assert result.stop_reason == "stopper: scenario ended"
    assert result.t_end == pytest.approx(0.005)
    assert ticker.log[-1][0] == 5_000_000


def test_remapping() -> None:
    with Graph(remap={"/b": "/echoed"}) as g:
        g.add(Ticker)
        g.add(Echo, remap={"/a": "/a"})
        out = g.collect("/echoed", Clock)
        g.run(until=0.004)
    assert len(out) == 2
    assert "/b" not in g.topics


def test_type_mismatch_is_refused() -> None:
    with Graph() as g:
        g.add(Ticker)
        with pytest.raises(GraphError, match="carries rosgraph_msgs/msg/Clock"):
            g.subscribe(Header, "/a", print)


def test_parameter_errors_name_file_key_and_range(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("ticker:\n  ros__parameters:\n    period: 20.0\n")
    with pytest.raises(ParameterError, match=rf"{bad}: period = 20.0 is outside \[1e-06, 10\] s"):
        Graph(param_files=[bad]).add(Ticker)
    typo = tmp_path / "typo.yaml"
    typo.write_text("ticker:\n  ros__parameters:\n    perod: 0.1\n")
    with pytest.raises(ParameterError, match=rf"{typo}: node 'ticker' has no parameter 'perod'"):
        Graph(param_files=[typo]).add(Ticker)
    with pytest.raises(ParameterError, match="--set: count = 0 is outside"):
        Graph(overrides={"ticker.count": 0}).add(Ticker)
    wildcard = tmp_path / "all.yaml"
    wildcard.write_text("/**:\n  ros__parameters:\n    unrelated: 1.0\n")
    Graph(param_files=[wildcard]).add(Ticker)  # values for other nodes under /** are fine


def test_realtime_paces_to_the_wall_clock() -> None:
    with Graph(overrides={"ticker.period": 0.01}) as g:
        g.add(Ticker)
        result = g.run(until=0.2, realtime=True)
    assert result.wall >= 0.19
    assert result.t_end == pytest.approx(0.2)
