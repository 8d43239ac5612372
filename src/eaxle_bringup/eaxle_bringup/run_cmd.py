"""``eaxle run``: the closed loop on a scenario, embedded, with progress, a bag and the metrics."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from eaxle_analysis.analyze import Evaluation, evaluate_runs
from eaxle_analysis.report import summary_text
from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import MODES, RunConfig, build, forcing
from eaxle_bringup.errors import EXIT_INTERRUPTED, SIGNAL_EXIT, UserError
from eaxle_params import argtypes, paramfile
from eaxle_runtime.graph import Graph, RunResult
from eaxle_runtime.recorder import Recorder

if TYPE_CHECKING:
    from eaxle_bringup.foxglove_live import FoxgloveLive

FOXGLOVE_PORT = 8765  # Foxglove's default for a WebSocket connection


def add_parser(sub: Any) -> None:
    """Register ``run``."""
    p = sub.add_parser(
        "run",
        help="run the closed loop (plant, supervisor, allocator, CAN bridge) on a scenario",
        description=(
            "Run the whole graph in one process on a simulated clock (deterministic lockstep): the plant "
            "`sim` with the scenario's driver, the `supervisor`, the `allocator` and the CAN `bridge`. "
            "Shows progress, records every topic into a rosbag2 MCAP bag with --record, prints the "
            "scenario's metrics and writes DIR/metrics.json. Ctrl-C (exit status 130) and SIGTERM (143) stop "
            "cleanly with the bag finalized; a run killed outright is rebuilt by `eaxle bag recover`."
        ),
    )
    p.add_argument("scenario", nargs="?", help="a shipped scenario name (see --list) or a scenario YAML file")
    p.add_argument("--list", action="store_true", help="list the shipped scenarios and exit")
    p.add_argument(
        "--mode",
        choices=MODES,
        help="auto: the supervisor decides; 1, 2A, 2B, 3: force that mode (the paper's comparisons); "
        "unset: supervisor.forced_mode decides (auto unless a --params file or --set forces one)",
    )
    p.add_argument(
        "--clutch",
        choices=("C1", "C2"),
        help="the clutch of a forced 2A/2B (C1 couples d_L–o_R: helps a left turn, aggregates left); "
        "unset: supervisor.forced_clutch (C1)",
    )
    p.add_argument("--record", metavar="DIR", type=Path, help="write the rosbag2 bag and metrics.json into DIR")
    p.add_argument("--overwrite", action="store_true", help="replace an existing bag in DIR")
    p.add_argument("--realtime", action="store_true", help="pace simulated time to the wall clock")
    p.add_argument(
        "--params",
        metavar="FILE",
        type=Path,
        action="append",
        default=[],
        help="extra ROS 2 parameter file (repeatable; later files win)",
    )
    p.add_argument(
        "--set",
        metavar="NODE.PARAM=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override one parameter, e.g. --set allocator.yaw_control.kp=800.0",
    )
    p.add_argument(
        "--duration",
        type=argtypes.positive,
        metavar="S",
        help="simulated seconds, > 0 (replaces the scenario's; shorter than its evaluation window: the metrics "
        "are marked partial, the run still succeeds)",
    )
    p.add_argument(
        "--via-can",
        action="store_true",
        help="close the loop through the CAN codec: bridge → virtual bus → ECU emulator → plant",
    )
    p.add_argument(
        "--foxglove",
        nargs="?",
        type=argtypes.integer(at_least=0, at_most=65535),
        const=FOXGLOVE_PORT,
        metavar="PORT",
        help=f"live view: serve every topic on ws://127.0.0.1:PORT (default {FOXGLOVE_PORT}; 0: any free port) "
        "for Foxglove; the run starts when a client subscribes",
    )
    p.set_defaults(handler=run)


def overrides(items: list[str]) -> dict[str, Any]:
    """``--set node.param=value`` items as one flat mapping."""
    out: dict[str, Any] = {}
    for item in items:
        node, name, value = paramfile.parse_override(item)
        out[f"{node}.{name}"] = value
    return out


class Progress:
    """Sim time, wall time and real-time factor on one refreshed terminal line (stderr, TTYs only)."""

    def __init__(self, stream: TextIO, duration: float | None) -> None:
        self.stream = stream
        self.tty = stream.isatty()
        self.duration = duration

    def __call__(self, t_sim: float, t_wall: float) -> None:
        if not self.tty:
            return
        rtf = t_sim / t_wall if t_wall > 0 else 0.0
        total = f" / {self.duration:.1f}" if self.duration else ""
        self.stream.write(f"\r  t = {t_sim:7.3f}{total} s   wall {t_wall:6.2f} s   {rtf:6.1f}× real time ")
        self.stream.flush()

    def done(self) -> None:
        if self.tty:
            self.stream.write("\n")


def run(args: argparse.Namespace) -> int:
    """Run the scenario; print and write its metrics."""
    if args.list:
        for path in scenarios.shipped():
            print(f"{path.stem:<28} {scenarios.describe(path)}")
        return 0
    if not args.scenario:
        raise UserError("give a SCENARIO: a shipped scenario's name (eaxle run --list shows them) or a scenario file")
    with tempfile.TemporaryDirectory(prefix="eaxle-run-") as tmp:
        # every run records: the metrics come from the bag, as `eaxle analyze` computes them
        record = args.record if args.record is not None else Path(tmp) / "bag"
        return run_and_report(args, record, keep=args.record is not None)


@dataclasses.dataclass(frozen=True)
class Outcome:
    """A finished closed-loop run: how it ended, its wall time, its bag's recorder and its metrics."""

    result: RunResult
    wall: float  # s, the run (without waiting for a live-view client or reading the bag back)
    recorder: Recorder | None
    evaluation: Evaluation  # the metrics from the bag, as `eaxle analyze` computes them


def closed_loop(
    cfg: RunConfig,
    realtime: bool = False,
    progress: Callable[[Graph, float | None], Callable[[float, float], None]] | None = None,
    live: FoxgloveLive | None = None,
) -> Outcome:
    """Run ``cfg``'s closed loop into its bag (``cfg.record``) and evaluate the bag.

    ``progress(graph, duration)`` is called once the graph is built and returns the per-step progress
    callback (``duration``: the scenario's simulated seconds, None when unbounded). With ``live``
    the run's topics are also served to Foxglove, and the run starts once a client subscribed.
    """
    if cfg.record is None:
        raise ValueError("closed_loop needs cfg.record: the metrics come from the bag")
    graph, recorder = build(cfg)
    duration = float(graph.hosts["sim"].parameter_values.get("scenario.duration", 0.0)) or None
    tick = progress(graph, duration) if progress is not None else None
    if live is not None:
        live.attach(graph)
    with graph:
        if live is not None:
            live.wait_for_client()
        t0 = time.perf_counter()
        result = graph.run(until=None if duration is None else duration + 1.0, realtime=realtime, progress=tick)
    wall = time.perf_counter() - t0
    return Outcome(result, wall, recorder, evaluate_runs([cfg.record]))


def run_and_report(args: argparse.Namespace, record: Path, keep: bool) -> int:
    """Run into the bag at ``record``; print the metrics and, if ``keep``, write ``record/metrics.json``."""
    cfg = RunConfig(
        scenario=scenarios.resolve(args.scenario),
        mode=args.mode,
        clutch=args.clutch,
        param_files=tuple(args.params),
        overrides=overrides(args.overrides),
        duration=args.duration,
        record=record,
        overwrite=args.overwrite,
        via_can=args.via_can,
    )
    live = None if args.foxglove is None else foxglove_server(args.foxglove)
    progress = Progress(sys.stderr, None)
    short: list[str] = []

    def start(graph: Graph, duration: float | None) -> Progress:
        for note in cfg.notes():
            print(f"eaxle run: note: {note}", file=sys.stderr)
        mode, clutch = forcing(graph)
        mode += f" ({clutch})" if clutch else ""
        print(f"eaxle run {cfg.scenario.stem}: mode {mode}{', via CAN' if cfg.via_can else ''}", file=sys.stderr)
        short.extend(filter(None, [window_not_reached(graph.hosts["sim"].parameter_values)]))
        if live is not None:
            print(f"foxglove: {live.url} (open it in Foxglove; waiting for a client)", file=sys.stderr, flush=True)
        progress.duration = duration
        return progress

    out = closed_loop(cfg, args.realtime, start, live)
    progress.done()
    result, ev = out.result, out.evaluation
    report(result, out.wall)
    if out.recorder is not None and keep:
        print(out.recorder.summary(), file=sys.stderr)
    print(summary_text(ev.results, ev.comparison, runs_only=True))
    if keep:
        print(f"\nbag: {record}\nmetrics: {ev.write_metrics(record / 'metrics.json')}")
    if short and result.signal is None:
        # a run asked to end inside or before its window did what was asked: the metrics it lacks are notes
        print(f"eaxle run: note: {short[0]}", file=sys.stderr)
        for reason in (*ev.partial, *ev.errors):
            print(f"eaxle run: note: {reason}", file=sys.stderr)
        return 0
    for reason in ev.partial:
        print(f"eaxle run: note: {reason}", file=sys.stderr)
    for error in ev.errors:
        print(f"eaxle run: {error}", file=sys.stderr)
    if result.signal is not None:
        print(f"stopped by {result.signal}: the bag holds the run up to the signal", file=sys.stderr)
        return SIGNAL_EXIT.get(result.signal, EXIT_INTERRUPTED)
    return 1 if ev.errors else 0


def window_not_reached(sim: Mapping[str, Any]) -> str | None:
    """What a run whose ``scenario.duration`` ends before its evaluation window ends misses, or None."""
    duration = float(sim.get("scenario.duration", 0.0))
    start, end = float(sim.get("scenario.eval_start", 0.0)), float(sim.get("scenario.eval_end", 0.0))
    if not (end > start and 0.0 < duration < end):
        return None
    return (
        f"the run ends at t = {duration:g} s, before the end of its evaluation window t ∈ [{start:g}, {end:g}] s "
        "(as --duration asked): its window metrics are partial or absent; exit status 0"
    )


def foxglove_server(port: int) -> FoxgloveLive:
    """The live view's server (foxglove-sdk is imported only when asked for)."""
    try:
        from eaxle_bringup.foxglove_live import FoxgloveLive
    except ImportError as exc:
        raise UserError(f"--foxglove needs the foxglove-sdk package ({exc}): pip install foxglove-sdk") from exc
    from eaxle_runtime.msgs import message_types

    return FoxgloveLive(message_types(), port=port)


def report(result: RunResult, wall: float) -> None:
    """One line on how the run ended."""
    print(
        f"ended at t = {result.t_end:.3f} s ({result.stop_reason}); {wall:.2f} s wall, "
        f"{result.t_end / wall if wall > 0 else 0:.1f}× real time",
        file=sys.stderr,
    )
