"""``eaxle graph``: the closed loop's wiring, or (``--ros``) the closed loop as ROS 2 processes."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import yaml

from eaxle_bringup import rosgraph, scenarios
from eaxle_bringup.closedloop import MODES, RunConfig, build
from eaxle_bringup.errors import writing
from eaxle_bringup.run_cmd import overrides
from eaxle_params import argtypes
from eaxle_runtime.graph import Graph
from eaxle_runtime.interface import TOPICS


def add_parser(sub: Any) -> None:
    """Register ``graph``."""
    p = sub.add_parser(
        "graph",
        help="show the closed loop's nodes and topics, or run it as ROS 2 processes (--ros)",
        description=(
            "Without --ros: build the embedded closed loop for SCENARIO and print every topic with its type, "
            "publishers, nominal rate, offered QoS and subscribers, and every service. With --ros: start each "
            "node as its own process with `ros2 run` "
            "(the plant as clock source in lockstep with the allocator), record the same topics with "
            "`ros2 bag record -s mcap --use-sim-time`, stop everything cleanly when the scenario ends and "
            "leave the bag in OUT/bag (needs a sourced ROS 2 Jazzy and the built workspace: "
            "scripts/ros_build.sh; source ros2_ws/activate.bash)."
        ),
    )
    p.add_argument("scenario", help="a shipped scenario name or a scenario YAML file")
    p.add_argument("--ros", action="store_true", help="run the graph as ROS 2 processes")
    p.add_argument("--prepare", metavar="DIR", type=Path,
                   help="write DIR/params.yaml, DIR/record_qos.yaml and DIR/launch.yaml (what --ros and "
                        "closed_loop.launch.py start) and exit")  # fmt: skip
    p.add_argument(
        "--no-record",
        action="store_true",
        help="with --prepare: no recorder will run (the plant waits for one /clock subscriber fewer, and less long)",
    )
    p.add_argument("--realtime", action="store_true",
                   help="ROS: the plant steps at the wall clock's pace without waiting for the controllers' "
                        "answers (default: lockstep, as fast as they answer)")  # fmt: skip
    p.add_argument(
        "--via-can",
        action="store_true",
        help="as for eaxle run; ROS: the bridge and the ECU emulator meet on python-can udp_multicast",
    )
    p.add_argument("--layout", choices=rosgraph.LAYOUTS, default="nodes",
                   help="ROS: nodes, every node its own process (default); controller, the supervisor, allocator and "
                        "bridge in one `ros2 run eaxle_bringup controller` process beside the plant")  # fmt: skip
    p.add_argument("--out", type=Path, default=Path("out/ros"), help="where --ros puts the bag, logs, params")
    p.add_argument("--mode", choices=MODES, help="as for eaxle run")
    p.add_argument("--clutch", choices=("C1", "C2"), help="as for eaxle run")
    p.add_argument("--params", metavar="FILE", type=Path, action="append", default=[], help="as for eaxle run")
    p.add_argument("--set", metavar="NODE.PARAM=VALUE", action="append", default=[], dest="overrides",
                   help="as for eaxle run")  # fmt: skip
    p.add_argument(
        "--timeout", type=argtypes.positive, default=600.0, help="wall seconds before --ros gives up (default 600)"
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print the wiring, or run under ROS 2 and report the bag."""
    cfg = RunConfig(
        scenario=scenarios.resolve(args.scenario),
        mode=args.mode,
        clutch=args.clutch,
        param_files=tuple(args.params),
        overrides=overrides(args.overrides),
        via_can=args.via_can,
    )
    if args.prepare is not None:
        launch = args.prepare / "launch.yaml"
        with writing(args.prepare):
            prepared = rosgraph.prepare(
                cfg, args.prepare, realtime=args.realtime, record=not args.no_record, layout=args.layout
            )
            launch.write_text(yaml.safe_dump(prepared.launch_info(), sort_keys=False))
        print(launch)
        return 0
    if not args.ros:
        graph, _ = build(cfg)
        with graph:
            print(wiring(graph))
        return 0
    result = rosgraph.run(cfg, args.out, timeout=args.timeout, realtime=args.realtime, layout=args.layout)
    for name, code in result.returncodes.items():
        print(f"{name:<11} exit {code:>4}   log {result.logs[name]}", file=sys.stderr)
    if not (result.bag / "metadata.yaml").exists():
        print(f"eaxle graph: no bag was written (see {result.logs['record']})", file=sys.stderr)
        return 1
    print(f"bag: {result.bag}")
    return 0 if all(code == 0 for code in result.returncodes.values()) else 1  # each ends cleanly on SIGINT


def wiring(graph: Graph) -> str:
    """The graph's topics (declared rate from :mod:`eaxle_runtime.interface`) and services, one line each."""
    rows = [("topic", "type", "publishers", "rate", "qos", "subscribers")]
    for name, top in sorted(graph.topics.items()):
        declared = next((spec for spec in TOPICS if spec.name == name), None)
        rate = "-" if declared is None else (f"{declared.rate_hz:g} Hz" if declared.rate_hz else "events")
        q = top.qos
        subs = ", ".join(sorted(set(top.readers()) - {"<graph>"})) or "-"
        pubs = ", ".join(top.publishers) or "-"
        rows.append((name, top.typename, pubs, rate, f"{q.reliability}/{q.durability}/{q.depth}", subs))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]) - 1)]
    lines = ["  ".join(f"{cell:<{w}}" for cell, w in zip(r, widths, strict=False)) + "  " + r[-1] for r in rows]
    for service, (server, srv) in sorted(graph.services().items()):
        lines.append(f"service {service} ({srv}) served by {server}")
    return "\n".join(line.rstrip() for line in lines)
