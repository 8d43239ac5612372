"""Real-time factor of the whole embedded graph on Scenario II (80 km/h, 5°, Mode 2A), with and without recording.

The graph of ``eaxle run``: plant ``sim``, ``supervisor``, ``allocator`` and the CAN ``bridge``
(mirroring its frames on /eaxle/can/tx while recording). Prints ``figure <name> <value> <unit>``
lines: the real-time factors (best of three runs each, interleaved), the graph thread's CPU per
simulated millisecond (least of three) and what recording adds to it, and where the time of a
simulated millisecond goes, node by node, unrecorded and recorded (the recorder's own work, its
serialization, chunks and file, counted apart; keeping the messages is the publish's, the bridge's mirror the bridge's).
"""

from __future__ import annotations

import collections
import signal
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from types import CodeType, FrameType
from typing import Any

from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_runtime import cdr, mcapwriter, recorder

SCENARIO = "scenario2_80kmh_5deg"
RECORDER = "recorder (keep, serialize, chunk, write)"
#: the recorder's code: its module, the MCAP writer and the serializers cdr.py generates
RECORDER_FILES = frozenset({recorder.__file__, mcapwriter.__file__, cdr.__file__})
DURATION = 28.0  # s: the step at 20 s and the paper's window t ∈ [24, 28] s


def config(record: Path | None) -> RunConfig:
    return RunConfig(scenario=scenarios.resolve(SCENARIO), mode="2A", clutch="C1", record=record, duration=DURATION)


def run(record: Path | None) -> tuple[float, float]:
    """Simulated seconds per wall second, and µs of the graph thread's CPU per simulated ms; bag finalization included.

    The CPU time is the thread's own (not the fdatasync thread's, nor the other jobs'): on a shared
    machine it varies far less than wall time.
    """
    graph, _ = build(config(record))
    t0, cpu = time.perf_counter(), time.thread_time()
    with graph:
        result = graph.run()
    return result.t_end / (time.perf_counter() - t0), (time.thread_time() - cpu) / result.t_end * 1e3


def per_node(record: Path | None = None, seconds: float = 6.0, interval: float = 2e-4) -> dict[str, float]:
    """µs of CPU per simulated ms spent in each node's callbacks (timers and subscriptions), and the recorder's.

    Sampled, not wrapped: every ``interval`` s of the process's CPU time (``ITIMER_PROF``) the
    sample goes to the recorder if its code is running (innermost on the Python stack: its flush
    runs inside the publishing node's callback), else to the node whose callback is on the stack,
    else to the graph (queue, timers, dispatch); the run's CPU time is shared out in proportion. A
    wrapper's clock reads would cost more than many small callbacks do, and wall time counts the
    other jobs on a loaded machine.
    """
    graph, _ = build(config(record))
    owner: dict[CodeType, str] = {}

    def note(node: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        code = getattr(getattr(fn, "__func__", fn), "__code__", None)
        if code is not None:
            owner[code] = node if owner.get(code, node) == node else f"{owner[code]}|{node}"
        return fn  # unchanged: only noted

    graph.instrument(note)
    samples: collections.Counter[str] = collections.Counter()

    def sample(signum: int, frame: FrameType | None) -> None:
        while frame is not None:
            code = frame.f_code
            node = RECORDER if code.co_filename in RECORDER_FILES or code.co_filename.startswith("<cdr ") else None
            node = node or owner.get(code)
            if node is not None:
                samples[node] += 1
                return
            frame = frame.f_back
        samples["graph (queue, timers, dispatch)"] += 1

    previous = signal.signal(signal.SIGPROF, sample)
    try:
        with graph:
            cpu = time.process_time()
            signal.setitimer(signal.ITIMER_PROF, interval, interval)
            result = graph.run(until=seconds)
            signal.setitimer(signal.ITIMER_PROF, 0.0)
            cpu = time.process_time() - cpu
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0.0)
        signal.signal(signal.SIGPROF, previous)
    us_per_ms = cpu / result.t_end * 1e3
    total = sum(samples.values())
    return {node: n / total * us_per_ms for node, n in samples.items()}


def main() -> None:
    build(config(None))[0].close()  # warm the numba cache
    runs: dict[bool, list[tuple[float, float]]] = {False: [], True: []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(3):  # interleaved, so both see the same load
            runs[False].append(run(None))
            runs[True].append(run(Path(tmp) / f"bag{i}"))
    plain, recorded = (max(rtf for rtf, _ in runs[r]) for r in (False, True))
    cpu_plain, cpu_recorded = (min(cpu for _, cpu in runs[r]) for r in (False, True))
    print(f"figure graph_rtf_scenario2 {plain:.1f} x")
    print(f"figure graph_rtf_recorded {recorded:.1f} x")
    print(f"figure graph_us_per_sim_ms {1e3 / plain:.1f} us")
    print(f"figure graph_cpu_us_per_sim_ms {cpu_plain:.1f} us")
    print(f"figure graph_recorded_cpu_us_per_sim_ms {cpu_recorded:.1f} us")
    print(f"figure graph_recording_cpu_us_per_sim_ms {cpu_recorded - cpu_plain:.1f} us")
    print("unrecorded:")
    for node, us in sorted(per_node().items(), key=lambda kv: -kv[1]):
        print(f"  {node:<40} {us:6.1f} µs of CPU per simulated ms")
    with tempfile.TemporaryDirectory() as tmp:
        shares = per_node(Path(tmp) / "bag")
    print("recorded:")
    for node, us in sorted(shares.items(), key=lambda kv: -kv[1]):
        print(f"  {node:<40} {us:6.1f} µs of CPU per simulated ms")
    print(f"figure graph_recorder_us_per_sim_ms {shares.get(RECORDER, 0.0):.1f} us")


if __name__ == "__main__":
    main()
