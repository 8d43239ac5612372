"""Embedded-graph throughput and what recording costs; how much a recording killed outright loses.

* Dispatch: one node publishes a prebuilt AxleState (a header and 37 fields) ``BURST`` times per
  1 ms tick to one subscriber, with and without the recorder (serialization, chunks, file).
* The closed loop's own message mix (one second of Scenario II, 80 km/h, 5°, Mode 2A): the
  recorder's cost per simulated millisecond, its messages replayed through a graph with and without it.
* SIGKILL: the recorded closed loop kills its own process group at several simulated times; the
  bag is recovered and the simulated time between the kill and its last AxleState is the loss.

Prints ``figure <name> <value> <unit>`` lines.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, ClassVar

from rosbags.rosbag2 import Reader

from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_runtime.bagrecover import recover
from eaxle_runtime.cdr import compile_serializer
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_STATE
from eaxle_runtime.messages import AxleState
from eaxle_runtime.recorder import Recorder

BURST = 100
SIM_SECONDS = 2.0
#: s of simulated time: before the first chunk, on a chunk's instant, between chunks, just before one
KILL_AT = (0.049, 0.3, 1.2345, 2.599, 5.0)


class Burst:
    NAME: ClassVar[str] = "burst"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.pub = AXLE_STATE.advertise(host)
        self.msg = self.pub.msg_type(mode=1, motor_speed_left=1000.0)
        host.create_timer(0.001, self.tick)

    def tick(self) -> None:
        publish = self.pub.publish
        for _ in range(BURST):
            publish(self.msg)

    def close(self) -> None:
        pass


class Killer:
    """Kills its process group with SIGKILL at the time of its only timer (``AT``)."""

    NAME: ClassVar[str] = "killer"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()
    AT = 1.0

    def __init__(self, host: Host) -> None:
        host.create_timer(self.AT, lambda: os.killpg(os.getpgrp(), signal.SIGKILL))

    def close(self) -> None:
        pass


def dispatch(record: Path | None) -> float:
    """Messages per wall second through the graph (publish + one delivery [+ record])."""
    g = Graph()
    if record is not None:
        Recorder(record, g.types).attach(g)
    sink: list[Any] = []
    with g:
        g.add(Burst)
        g.subscribe(AxleState, AXLE_STATE.name, sink.append)
        t0 = time.perf_counter()
        result = g.run(until=SIM_SECONDS)
        g.close()  # includes finalizing the bag
        wall = time.perf_counter() - t0
    return result.published[AXLE_STATE.name] / wall


def scenario(record: Path | None, duration: float) -> RunConfig:
    return RunConfig(
        scenario=scenarios.resolve("scenario2_80kmh_5deg"), mode="2A", clutch="C1", record=record, duration=duration
    )


def closed_loop_recording_us(tmp: Path) -> float:
    """µs per simulated ms the recorder spends on the closed loop's messages (best of 5 replays)."""
    graph, _ = build(scenario(None, 1.0))
    published: list[tuple[str, int, Any]] = []

    def keep(top: Any) -> None:
        top.add_sink(lambda t_ns, msg, name=top.name: published.append((name, t_ns, msg)))

    graph.on_topic(keep)
    with graph:
        result = graph.run()
    best = {False: float("inf"), True: float("inf")}
    for i in range(5):
        for recorded in (False, True):  # the replay's own publishing, then with the recorder: the difference
            g = Graph()
            rec = Recorder(tmp / f"replay{i}", g.types) if recorded else None
            if rec is not None:
                rec.attach(g)
            for name, top in graph.topics.items():
                g.topic(name, top.msg_type, top.qos)
            t0 = time.perf_counter()
            for name, t_ns, msg in published:
                g.now_ns = t_ns
                g.publish(name, msg)
            if rec is not None:
                rec._flush()  # the last chunk, as close() writes it
            best[recorded] = min(best[recorded], time.perf_counter() - t0)
            for name, top in g.topics.items():
                top.published = result.published[name]  # for the recorder's completeness check
            g.close()
    return (best[True] - best[False]) / (result.t_end * 1e3) * 1e6


def killed_run(bag: Path, at: float) -> None:
    """The recorded closed loop, killing its process group at ``at`` s (run as a child of this script)."""
    Killer.AT = at
    graph, _ = build(scenario(bag, at + 1.0))
    graph.add(Killer)
    graph.run()


def sigkill_loss_ms(tmp: Path, at: float) -> float:
    """Simulated ms between a SIGKILL at ``at`` and the last AxleState of the recovered bag."""
    bag = tmp / f"killed_{at:g}"
    subprocess.run([sys.executable, __file__, "--kill-at", str(at), str(bag)], start_new_session=True, check=False)
    recover(bag)
    with Reader(bag) as reader:
        stamps = [t for c, t, _ in reader.messages() if c.topic == AXLE_STATE.name]
    return at * 1e3 - max(stamps, default=0) / 1e6


def main() -> None:
    plain = max(dispatch(None) for _ in range(3))
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        recorded = max(dispatch(tmp / f"bag{i}") for i in range(3))
        loop_us = closed_loop_recording_us(tmp)
        losses = {at: sigkill_loss_ms(tmp, at) for at in KILL_AT}
    from eaxle_runtime.msgs import message_types

    types = message_types()
    ser = compile_serializer(types.store, AXLE_STATE.typename)
    msg = AxleState()
    n = 100_000
    t0 = time.perf_counter()
    for _ in range(n):
        ser(msg)
    ser_us = (time.perf_counter() - t0) / n * 1e6
    print(f"figure graph_dispatch_msgs_per_s {plain:.0f} msg/s")
    print(f"figure graph_recorded_msgs_per_s {recorded:.0f} msg/s")
    print(f"figure record_cost_per_msg_us {1e6 / recorded - 1e6 / plain:.2f} us")
    print(f"figure cdr_serialize_axle_state_us {ser_us:.2f} us")
    print(f"figure record_closed_loop_us_per_sim_ms {loop_us:.1f} us")
    for at, loss in losses.items():
        print(f"  SIGKILL at t = {at:g} s: {loss:.1f} ms of simulated time lost")
    print(f"figure sigkill_loss_ms_max {max(losses.values()):.1f} ms")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--kill-at":
        killed_run(Path(sys.argv[3]), float(sys.argv[2]))
    else:
        main()
