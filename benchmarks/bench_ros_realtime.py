"""The closed loop as ROS 2 processes in real time: does the controller answer every 1 kHz plant step?

Where ROS 2 Jazzy is installed (``/opt/ros/jazzy`` or ``$EAXLE_ROS_SETUP``) this starts, inside a
loopback-only network namespace, ``ros2 bag record`` and the loop in a process *layout*
(:data:`eaxle_bringup.rosgraph.LAYOUTS`: ``nodes``, ``sim``, ``supervisor``, ``allocator`` and
``bridge`` each its own ``ros2 run``; ``controller``, ``sim`` and one ``ros2 run eaxle_bringup
controller`` hosting the other three), with the plant paced to the wall clock and waiting for each
answer only until the next step's deadline (``clock.rate 1``, lockstep with deadlines: what
``eaxle graph --ros --realtime`` and ``realtime:=true`` run). Elsewhere it prints one ``skip``
line with the reason and exits 0.

What it measures, from the bag: the recorder runs on the wall clock, so each message's MCAP
``log_time`` is when the recorder received it and ``publish_time`` is the publisher's DDS source
timestamp (rosbag2 writes both). For plant step k (AxleState stamped k):

* latency: the recorder's receipt of the AxleCommand stamped k minus the plant's publish of
  AxleState k (a third subscriber's view of "command received"), p50/p99/max;
* answered in the step: that AxleCommand was received before the plant published step k + 1; a
  deadline miss otherwise, per 10^4 steps. The plant's own count (the steps it took without the
  answer, from its log) is printed beside it (``…_plant_went_ahead``);
* messages lost: every process logs what it published per topic when it ends; each count is held
  to the bag's (``…_lost``: published, not in the bag), and plant steps missing from the bag;
* the plant's own pace: simulated over wall time, and its step intervals;
* CPU of each process (its process tree) in % of one core while the plant steps, and per plant step;
* Scenario I (Mode 2B, C1) escape time against the same run embedded.

The machine's load averages are printed first, before each run and last: on a shared machine they
decide the figures. Runs: Scenario I ``--runs`` times (the escape time) and ``straight_gentle``
(10 s, 10^4 steps, for the statistics), per layout (``--layout NAME``, default all).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import shlex
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import psutil
from mcap.reader import make_reader

from eaxle_analysis.analyze import evaluate_runs
from eaxle_bringup import rosgraph, scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE

ROOT = Path(__file__).resolve().parents[1]
ROS_SETUP = Path(os.environ.get("EAXLE_ROS_SETUP", "/opt/ros/jazzy/setup.bash"))
ACTIVATE = ROOT / "ros2_ws" / "activate.bash"
MS = 1_000_000
Run = tuple[str, str, str | None]  # scenario, mode, clutch
ESCAPE: Run = ("scenario1_split_mu", "2B", "C1")
LONG: Run = ("straight_gentle", "auto", None)
SAMPLE = 0.1  # s between CPU samples

WENT_AHEAD = re.compile(r"(\d+) steps; went ahead without an answer [^:]*: (.*)$", re.M)


def unavailable() -> str | None:
    """Why this machine cannot run the benchmark (None: it can)."""
    if not ROS_SETUP.exists():
        return f"no ROS 2 Jazzy at {ROS_SETUP.parent} (set EAXLE_ROS_SETUP)"
    probe = subprocess.run(["unshare", "-n", "true"], capture_output=True, text=True, check=False)
    if probe.returncode != 0:
        return f"cannot create a loopback-only network namespace (unshare -n): {probe.stderr.strip()}"
    return None


@dataclasses.dataclass
class RunFigures:
    """One ROS run, measured."""

    steps: int  # plant steps taken (the last AxleState stamp / 1 ms)
    latency_us: np.ndarray  # per answered step
    in_step: int  # steps answered before the plant's next step
    unanswered: int  # steps without any AxleCommand in the bag
    missing: int  # plant steps whose AxleState is not in the bag
    step_us: np.ndarray  # plant publish intervals
    cpu: dict[str, float]  # % of one core while the plant stepped
    bag: Path
    lost: dict[str, int] = dataclasses.field(default_factory=dict)  # per topic: published, not in the bag
    went_ahead: int = 0  # the plant's count: steps taken without the AxleCommand of the step before


def stamp_of(data: bytes) -> int:
    """The header stamp (ns) of a CDR message whose first field is a std_msgs/Header."""
    sec, nanosec = struct.unpack_from("<iI", data, 4)
    return int(sec) * 1_000_000_000 + int(nanosec)


def read_timing(bag: Path) -> tuple[dict[int, int], dict[int, int]]:
    """{stamp: publish_time} of the AxleStates and {stamp: log_time} of the AxleCommands."""
    published: dict[int, int] = {}
    received: dict[int, int] = {}
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        for _, channel, msg in make_reader(f).iter_messages(topics=[AXLE_STATE.name, AXLE_CMD.name]):
            if channel.topic == AXLE_STATE.name:
                published[stamp_of(msg.data)] = msg.publish_time
            else:
                received.setdefault(stamp_of(msg.data), msg.log_time)
    return published, received


def bag_counts(bag: Path) -> dict[str, int]:
    """Messages per topic in the bag (its MCAP summary)."""
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    counts = summary.statistics.channel_message_counts
    return {ch.topic: counts.get(cid, 0) for cid, ch in summary.channels.items()}


def published(logs: list[Path]) -> tuple[dict[str, int], int]:
    """(per-topic publish counts every process logged at its end, the plant's steps without an answer)."""
    counts: dict[str, int] = {}
    went_ahead = 0
    for log in logs:
        text = log.read_text(errors="replace")
        for topic, n in rosgraph.published_counts(text).items():
            counts[topic] = counts.get(topic, 0) + n
        for m in WENT_AHEAD.finditer(text):
            went_ahead = int(dict(item.rsplit(" ", 1) for item in m.group(2).split(", ")).get(AXLE_CMD.name, 0))
    return counts, went_ahead


def measure(bag: Path, cpu: dict[str, float]) -> RunFigures:
    published, received = read_timing(bag)
    stamps = sorted(published)
    steps = stamps[-1] // MS if stamps else 0
    latency, in_step, unanswered = [], 0, 0
    for i, k in enumerate(stamps):
        if k not in received:
            unanswered += 1
            continue
        latency.append((received[k] - published[k]) / 1e3)
        if i + 1 < len(stamps) and received[k] <= published[stamps[i + 1]]:
            in_step += 1
    pubs = np.array([published[k] for k in stamps], dtype=np.int64)
    return RunFigures(steps, np.array(latency), in_step, unanswered, steps - len(stamps), np.diff(pubs) / 1e3, cpu,
                      bag)  # fmt: skip


class CpuMeter:
    """CPU seconds of each started process tree, sampled every SAMPLE s (the last sample is kept)."""

    def __init__(self) -> None:
        self.samples: dict[str, list[tuple[float, float]]] = {}
        self.procs: dict[str, psutil.Process] = {}

    def add(self, name: str, pid: int) -> None:
        self.procs[name] = psutil.Process(pid)
        self.samples[name] = []

    def sample(self) -> None:
        now = time.monotonic()
        for name, proc in self.procs.items():
            try:
                tree = [proc, *proc.children(recursive=True)]
                cpu = sum(p.cpu_times().user + p.cpu_times().system for p in tree)
            except psutil.Error:
                continue  # exited: its last sample stands
            self.samples[name].append((now, cpu))

    def percent(self, start: float, end: float) -> dict[str, float]:
        """% of one core of each process between the wall times ``start`` and ``end``."""
        out = {}
        for name, samples in self.samples.items():
            inside = [(t, c) for t, c in samples if start <= t <= end]
            if len(inside) >= 2:
                (t0, c0), (t1, c1) = inside[0], inside[-1]
                out[name] = 100.0 * (c1 - c0) / (t1 - t0)
        return out


def loads() -> str:
    return "/".join(f"{x:.2f}" for x in os.getloadavg())


def ros_run(
    layout: str, scenario: str, mode: str, clutch: str | None, out: Path, fifo: int = 0, timeout: float = 300.0
) -> RunFigures:
    """One real-time run of ``scenario`` in ``layout``, recorded on the wall clock, then measured.

    ``fifo`` > 0: every process runs ``SCHED_FIFO`` at that priority (``chrt -f``), as a real-time
    Linux deployment would run it, so that other load on the machine does not delay its wake-ups.
    """
    print(f"# {layout} {scenario}: load average {loads()} (1/5/15 min)", file=sys.stderr, flush=True)
    cfg = RunConfig(scenario=scenarios.resolve(scenario), mode=mode, clutch=clutch)
    prepared = rosgraph.prepare(cfg, out, realtime=True, record_sim_time=False, layout=layout)
    bag = out / "bag"
    record = prepared.record(bag, sim_time=False)  # log_time: the wall-clock receipt
    procs: dict[str, subprocess.Popen[bytes]] = {}
    meter = CpuMeter()

    def start(name: str, argv: list[str]) -> None:
        argv = ["chrt", "-f", str(fifo), *argv] if fifo else argv
        with (out / f"{name}.log").open("wb") as log:
            procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        meter.add(name, procs[name].pid)

    start("record", record)
    for name in prepared.nodes:
        start(name, prepared.ros_run(name))
    end = time.monotonic() + timeout
    try:
        while procs["sim"].poll() is None and time.monotonic() < end:
            meter.sample()
            time.sleep(SAMPLE)
        t_end = time.monotonic()
        time.sleep(0.5)  # the answers to the last steps reach the recorder
    finally:
        for name in [n for n in procs if n != "record"] + ["record"]:
            rosgraph.stop(procs[name])
    figures = measure(bag, {})
    # CPU over the middle of the stepping (the plant stepped figures.steps ms, at most real time)
    stepping = figures.steps / 1000.0
    figures.cpu = meter.percent(t_end - 0.9 * stepping, t_end - 0.1 * stepping)
    counts, figures.went_ahead = published([out / f"{name}.log" for name in prepared.nodes])
    in_bag = bag_counts(bag)
    figures.lost = {topic: n - in_bag.get(topic, 0) for topic, n in counts.items() if topic in prepared.topics}
    return figures


def embedded_escape(out: Path) -> float:
    """Scenario I's escape time of the embedded run (the reference)."""
    scenario, mode, clutch = ESCAPE
    cfg = RunConfig(scenario=scenarios.resolve(scenario), mode=mode, clutch=clutch, record=out)
    graph, _ = build(cfg)
    with graph:
        graph.run()
    return escape_time(out)


def escape_time(bag: Path) -> float:
    """The run's Scenario I escape time; NaN when the vehicle did not escape (a run that fell back to safe)."""
    ev = evaluate_runs([bag])
    metrics = ev.results[0].metrics
    assert metrics is not None, ev.errors
    if metrics.escape is None or metrics.escape.escape_time is None:
        return float("nan")
    return float(metrics.escape.escape_time)


def figure(name: str, value: float, unit: str) -> None:
    print(f"figure {name} {value:.6g} {unit}", flush=True)


def report(layout: str, runs: list[RunFigures], escapes: list[float], reference: float) -> None:
    steps = sum(r.steps for r in runs)
    latency = np.concatenate([r.latency_us for r in runs])
    in_step = sum(r.in_step for r in runs)
    intervals = np.concatenate([r.step_us for r in runs])
    p = f"ros_{layout}"
    figure(f"{p}_steps", steps, "steps")
    figure(f"{p}_answered_in_step", 100.0 * in_step / steps, "%")
    figure(f"{p}_deadline_misses", 1e4 * (steps - in_step) / steps, "per_1e4_steps")
    figure(f"{p}_unanswered", sum(r.unanswered for r in runs), "steps")
    for q in (50, 99):
        figure(f"{p}_latency_p{q}", float(np.percentile(latency, q)), "us")
    figure(f"{p}_latency_max", float(latency.max()), "us")
    wall = sum(float(r.step_us.sum()) for r in runs) / 1e6
    figure(f"{p}_plant_rtf", sum(len(r.step_us) for r in runs) * 1e-3 / wall, "x_real_time")
    figure(f"{p}_plant_step_p50", float(np.percentile(intervals, 50)), "us")
    figure(f"{p}_plant_step_p99", float(np.percentile(intervals, 99)), "us")
    figure(f"{p}_plant_went_ahead", 1e4 * sum(r.went_ahead for r in runs) / steps, "per_1e4_steps")
    figure(f"{p}_bag_missing_axle_state", sum(r.missing for r in runs), "messages")
    figure(f"{p}_lost", sum(n for r in runs for n in r.lost.values()), "messages")
    for topic in sorted({t for r in runs for t in r.lost}):
        figure(f"{p}_lost_{topic.strip('/').replace('/', '_')}", sum(r.lost.get(topic, 0) for r in runs), "messages")
    long = runs[-1]
    steps_per_s = len(long.step_us) / (float(long.step_us.sum()) / 1e6)  # the plant's achieved rate
    for name, pct in sorted(long.cpu.items()):
        figure(f"{p}_cpu_{name}", pct, "%core")
        figure(f"{p}_cpu_per_step_{name}", pct / 100.0 / steps_per_s * 1e6, "us")  # less load-dependent
    for i, t in enumerate(escapes):
        figure(f"{p}_escape_s1_run{i + 1}", t, "s")
    escaped = [t for t in escapes if not np.isnan(t)]
    figure(f"{p}_escaped_runs", len(escaped), "runs")
    mean = float(np.mean(escaped)) if escaped else float("nan")
    figure(f"{p}_escape_s1", mean, "s")
    figure(f"{p}_escape_vs_embedded", 100.0 * (mean / reference - 1.0), "%")


def inside(args: argparse.Namespace) -> int:
    """In the namespace, with ROS sourced: run and report every asked-for layout."""
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench-ros-"))
    figure("machine_load_1min_start", os.getloadavg()[0], "runnable")  # a shared machine skews every figure
    figure("machine_load_5min_start", os.getloadavg()[1], "runnable")
    reference = embedded_escape(out / "embedded")
    figure("embedded_escape_s1", reference, "s")
    for layout in args.layout:
        runs, escapes = [], []
        for i in range(args.runs):
            scenario, mode, clutch = ESCAPE
            r = ros_run(layout, scenario, mode, clutch, out / layout / f"s1_{i + 1}", args.fifo)
            runs.append(r)
            escapes.append(escape_time(r.bag))
        scenario, mode, clutch = LONG
        runs.append(ros_run(layout, scenario, mode, clutch, out / layout / "long", args.fifo))
        report(layout + ("_fifo" if args.fifo else ""), runs, escapes, reference)
        figure(f"machine_load_1min_after_{layout}", os.getloadavg()[0], "runnable")
    figure("machine_load_1min_end", os.getloadavg()[0], "runnable")
    figure("machine_load_5min_end", os.getloadavg()[1], "runnable")
    print(f"bench_ros_realtime: runs in {out}", file=sys.stderr)
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--layout", action="append", choices=rosgraph.LAYOUTS, help="process layout (default: all)")
    parser.add_argument("--runs", type=int, default=3, help="Scenario I runs per layout (escape time)")
    parser.add_argument("--out", help="keep the runs here (default: a temporary folder)")
    parser.add_argument("--fifo", type=int, default=0, metavar="PRIO",
                        help="run every ROS process SCHED_FIFO at PRIO (chrt -f; default 0: the normal scheduler)")
    parser.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    args.layout = args.layout or list(rosgraph.LAYOUTS)
    if args.inside:
        return inside(args)
    reason = unavailable()
    if reason is not None:
        print(f"skip bench_ros_realtime: {reason}")
        return 0
    build_ws = subprocess.run([str(ROOT / "scripts" / "ros_build.sh")], capture_output=True, text=True, check=False)
    if build_ws.returncode != 0:
        print(f"skip bench_ros_realtime: scripts/ros_build.sh failed: {build_ws.stderr.strip()[-500:]}")
        return 0
    argv = [sys.executable, str(Path(__file__).resolve()), "--inside", "--runs", str(args.runs)]
    argv += ["--fifo", str(args.fifo)]
    argv += [arg for layout in args.layout for arg in ("--layout", layout)]
    argv += ["--out", args.out] if args.out else []
    script = (
        f"source {shlex.quote(str(ACTIVATE))}\nexport ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST\nexec {shlex.join(argv)}"
    )
    return subprocess.run(rosgraph.in_loopback_namespace(script), check=False).returncode


if __name__ == "__main__":
    sys.exit(main())
