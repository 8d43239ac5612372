"""Real-time factor of the whole embedded graph on Scenario II (80 km/h, 5°, Mode 2A), with and without recording.

The graph of ``eaxle run``: plant ``sim``, ``supervisor``, ``allocator`` and the CAN ``bridge``
(mirroring its frames on /eaxle/can/tx). Prints ``figure <name> <value> <unit>`` lines
and where the time of a simulated millisecond goes, node by node.
"""

from __future__ import annotations

import collections
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build

SCENARIO = "scenario2_80kmh_5deg"
DURATION = 28.0  # s: the step at 20 s and the paper's window t ∈ [24, 28] s


def config(record: Path | None) -> RunConfig:
    return RunConfig(scenario=scenarios.resolve(SCENARIO), mode="2A", clutch="C1", record=record, duration=DURATION)


def rtf(record: Path | None) -> float:
    """Simulated seconds per wall second, bag finalization included."""
    graph, _ = build(config(record))
    t0 = time.perf_counter()
    with graph:
        result = graph.run()
    return result.t_end / (time.perf_counter() - t0)


def per_node(seconds: float = 6.0) -> dict[str, float]:
    """µs per simulated ms spent in each node's callbacks (timers and subscriptions), unrecorded."""
    graph, _ = build(config(None))
    spent: dict[str, float] = collections.defaultdict(float)

    def timed(node: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        def call(*args: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args)
            finally:
                spent[node] += time.perf_counter() - t

        return call

    graph.instrument(timed)
    with graph:
        t0 = time.perf_counter()
        result = graph.run(until=seconds)
        wall = time.perf_counter() - t0
    out = {node: s / result.t_end * 1e3 for node, s in spent.items()}
    out["graph (queue, timers, dispatch)"] = wall / result.t_end * 1e3 - sum(out.values())
    return out


def main() -> None:
    build(config(None))[0].close()  # warm the numba cache
    plain = max(rtf(None) for _ in range(2))
    with tempfile.TemporaryDirectory() as tmp:
        recorded = max(rtf(Path(tmp) / f"bag{i}") for i in range(2))
    print(f"figure graph_rtf_scenario2 {plain:.1f} x")
    print(f"figure graph_rtf_recorded {recorded:.1f} x")
    print(f"figure graph_us_per_sim_ms {1e3 / plain:.1f} us")
    for node, us in sorted(per_node().items(), key=lambda kv: -kv[1]):
        print(f"  {node:<34} {us:6.1f} µs per simulated ms")


if __name__ == "__main__":
    main()
