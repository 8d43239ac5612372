"""The closed loop as separate ROS 2 processes, launch-free, and what the launch files start.

Each process starts with ``ros2 run <package> <executable>`` and the run's parameters in one ROS 2
parameter file; ``ros2 bag record -s mcap --use-sim-time`` records the same topics as the embedded
run, with the same run information in the bag's custom_data. :func:`prepare` writes those files
(``eaxle graph --prepare DIR``, which ``closed_loop.launch.py`` calls), :func:`run` starts them.
Two process layouts (:data:`LAYOUTS`): ``nodes``, every node its own process, and ``controller``,
the supervisor, the allocator and the bridge in one ``ros2 run eaxle_bringup controller`` process
(:mod:`eaxle_runtime.ros_host.container`), next to the plant.

The plant is the clock source. By default it steps in lockstep with the allocator's AxleCommand
answers (``clock.lockstep``), as fast as they come, so the run follows the embedded run's schedule;
with ``realtime`` it steps at the wall clock's pace and waits for each answer only until the next
step's deadline, as a real controller would see it (it counts the steps that went ahead without).
Either way it first waits until each of its topics, and each topic the recorder records, has its
subscribers (``clock.subscribers``: the processes that subscribe, and the recorder). When the plant
ends the scenario, the others get SIGINT, the recorder last, and the bag is checked like an
embedded one.

Needs a sourced ROS 2 Jazzy environment with the workspace built (``scripts/ros_build.sh``).
"""

from __future__ import annotations

import dataclasses
import os
import re
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import yaml

from eaxle_bringup.closedloop import RunConfig, build, run_information
from eaxle_bringup.rosentry import CONTROLLER
from eaxle_params import paramfile
from eaxle_runtime.graph import Graph
from eaxle_runtime.interface import AXLE_CMD, CLOCK, ECU_AXLE_CMD, MODE

#: (package, executable) of each node class name, as ``ros2 run`` finds them.
EXECUTABLES = {
    "sim": ("eaxle_plant", "sim"),
    "supervisor": ("eaxle_supervisor", "supervisor"),
    "allocator": ("eaxle_tv", "allocator"),
    "bridge": ("eaxle_can", "bridge"),
    "ecu": ("eaxle_can", "ecu"),
    "controller": ("eaxle_bringup", "controller"),
}
#: the process layouts: every node its own process, or the controller nodes in one process
LAYOUTS = ("nodes", "controller")
#: the CAN bus between the bridge and ECU processes of a --via-can ROS run (python-can udp_multicast;
#: keep it inside a loopback-only network namespace)
UDP_GROUP = "239.74.163.2"
#: turns a fresh network namespace (``unshare -n``) into a loopback-only network that carries DDS
#: discovery and udp_multicast: nothing a test or benchmark sends leaves the machine
LOOPBACK_NETNS = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo"
#: the plant's command input when the loop closes through the ECUs (as in the embedded graph)
VIA_CAN_REMAP = f"{AXLE_CMD.name}:={ECU_AXLE_CMD.name}"


@dataclasses.dataclass
class RosRun:
    """What a ROS run left: the bag and each process's exit code and log."""

    bag: Path
    returncodes: dict[str, int]
    logs: dict[str, Path]


@dataclasses.dataclass(frozen=True)
class Prepared:
    """The files and command lines of a ROS run: every node's parameters, what to record."""

    params: Path
    record_qos: Path
    nodes: tuple[str, ...]  # start order: the controllers, the plant last
    remaps: dict[str, tuple[str, ...]]  # node -> ``-r from:=to`` rules
    topics: tuple[str, ...]
    custom_data: dict[str, str]

    def ros_run(self, name: str) -> list[str]:
        """``ros2 run`` of node ``name`` with the run's parameter file."""
        pkg, exe = EXECUTABLES[name]
        remaps = [arg for rule in self.remaps.get(name, ()) for arg in ("-r", rule)]
        return ["ros2", "run", pkg, exe, "--ros-args", "--params-file", str(self.params), *remaps]

    def record(self, bag: Path, sim_time: bool = True) -> list[str]:
        """``ros2 bag record`` of the run's topics into ``bag`` with the run information.

        With ``sim_time`` the bag's receive times (MCAP log_time) are simulated time, else wall time.
        """
        custom = [f"{k}={v}" for k, v in self.custom_data.items()]
        return ["ros2", "bag", "record", "-s", "mcap", "-o", str(bag), *["--use-sim-time"] * sim_time,
                "--qos-profile-overrides-path", str(self.record_qos),
                "--topics", *self.topics, "--custom-data", *custom]  # fmt: skip

    def _node_info(self, name: str) -> dict[str, Any]:
        pkg, exe = EXECUTABLES[name]
        # the controller's nodes keep their own names (a launch `name` would rename every one of them)
        return {"name": None if name == "controller" else name, "package": pkg, "executable": exe,
                "remaps": list(self.remaps.get(name, ()))}  # fmt: skip

    def launch_info(self) -> dict[str, Any]:
        """What ``closed_loop.launch.py`` reads (``launch.yaml``)."""
        return {
            "params": str(self.params),
            "record_qos": str(self.record_qos),
            "nodes": [self._node_info(n) for n in self.nodes],
            "topics": list(self.topics),
            "custom_data": self.custom_data,
        }


def processes(names: tuple[str, ...], layout: str) -> dict[str, str]:
    """The process of each node of the run in ``layout`` (the controller's nodes share one)."""
    if layout not in LAYOUTS:
        raise ValueError(f"layout {layout!r}: one of {', '.join(LAYOUTS)}")
    return {n: "controller" if layout == "controller" and n in CONTROLLER else n for n in names}


def subscriber_counts(graph: Graph, proc: dict[str, str], recorded: set[str], record_sim_time: bool) -> dict[str, int]:
    """The ROS subscriptions each topic will have: one per subscribing process, and the recorder's.

    A separate node subscribes for itself, the controller process once per topic that none of its
    nodes publishes (it delivers its own nodes' messages in-process); the nodes that run on
    ``use_sim_time`` (every separate one but the plant) and a recorder on simulated time read
    ``/clock``.
    """
    counts: dict[str, int] = {}
    for name, top in graph.topics.items():
        publishing = {proc[n] for n in top.publishers if n in proc}
        readers = {proc[n] for n in top.readers() if n in proc}
        readers -= {"controller"} & publishing
        counts[name] = len(readers) + int(name in recorded)
    separate = [p for p in set(proc.values()) if p not in ("sim", "controller")]
    counts[CLOCK.name] = len(separate) + int(record_sim_time and bool(recorded))
    return {name: n for name, n in counts.items() if n}


def clock_values(lockstep_topics: list[str], subscribers: dict[str, int], realtime: bool) -> dict[str, Any]:
    """The plant's clock-source parameters: lockstep as fast as answers come, or in real time with deadlines."""
    return {
        "clock.lockstep": True,
        "clock.rate": 1.0 if realtime else 0.0,
        "clock.wait_for_subscribers": subscribers.get(CLOCK.name, 0),
        "clock.subscribers": [f"{topic}={n}" for topic, n in sorted(subscribers.items()) if topic != CLOCK.name],
        "clock.lockstep_topics": lockstep_topics,
    }


def prepare(
    cfg: RunConfig,
    out: Path,
    realtime: bool = False,
    record: bool = True,
    record_sim_time: bool = True,
    layout: str = "nodes",
) -> Prepared:
    """Write ``out/params.yaml`` (every node) and ``out/record_qos.yaml``; say what to start.

    ``record``: a recorder will run (the plant waits for its subscriptions); ``record_sim_time``:
    it runs on ``/clock`` (``--use-sim-time``), so the plant waits for its subscription there too.
    ``layout``: one of :data:`LAYOUTS`.

    The embedded graph of the same run gives the topics to record, the run information, who
    subscribes to what and the supervisor's period (a lockstep plant waits for its ModeState at
    every one).
    """
    out.mkdir(parents=True, exist_ok=True)
    graph, _ = build(dataclasses.replace(cfg, record=None))
    with graph:
        topics = tuple(sorted(graph.topics))
        info = run_information(graph, cfg)
        mode_period = 1.0 / float(graph.hosts["supervisor"].parameter_values["rate_hz"])
        names = tuple(graph.hosts)
        proc = processes(names, layout)
        subscribers = subscriber_counts(graph, proc, set(topics) if record else set(), record_sim_time)
    files = [cfg.scenario, *cfg.param_files]
    overrides = cfg.all_overrides()
    if cfg.via_can:  # processes share no in-process bus: the bridge and the ECUs meet on udp_multicast
        for node in ("bridge", "ecu"):
            if f"{node}.interface" not in cfg.overrides:
                overrides[f"{node}.interface"] = "udp_multicast"
                overrides[f"{node}.channel"] = UDP_GROUP
    values: dict[str, dict[str, Any]] = {}
    for name in names:
        given = paramfile.for_node(name, files).values
        given.update({k[len(name) + 1 :]: v for k, v in overrides.items() if k.startswith(name + ".")})
        values[name] = given
    lockstep_topics = [AXLE_CMD.name, f"{MODE.name}@{mode_period:g}"]
    values["sim"].update(clock_values(lockstep_topics, subscribers, realtime))
    params = out / "params.yaml"
    params.write_text(paramfile.dump(values))
    qos = out / "record_qos.yaml"  # the recorder keeps everything it was sent until it is written
    qos.write_text(yaml.safe_dump({t: {"history": "keep_all", "reliability": "reliable"} for t in topics}))
    remaps: dict[str, tuple[str, ...]] = {"sim": (VIA_CAN_REMAP,)} if cfg.via_can else {}
    started = tuple(dict.fromkeys(p for p in proc.values() if p != "sim"))
    return Prepared(params, qos, (*started, "sim"), remaps, topics, info)


def run(cfg: RunConfig, out: Path, timeout: float = 600.0, realtime: bool = False, layout: str = "nodes") -> RosRun:
    """Start the processes and the recorder, wait for the plant to end the scenario, stop the rest."""
    prepared = prepare(cfg, out, realtime=realtime, layout=layout)
    bag = out / "bag"
    env = dict(os.environ)
    procs: dict[str, subprocess.Popen[bytes]] = {}
    logs: dict[str, Path] = {}

    def start(name: str, argv: list[str]) -> None:
        logs[name] = out / f"{name}.log"
        with logs[name].open("wb") as log:
            procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)

    try:
        start("record", prepared.record(bag))
        for name in prepared.nodes:
            start(name, prepared.ros_run(name))
        deadline = time.monotonic() + timeout
        while procs["sim"].poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        # a signal now (Ctrl-C again, SIGTERM) waits until every process is stopped, the bag finalized
        held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            for name in [n for n in ("sim", *prepared.nodes[:-1], "record") if n in procs]:
                stop(procs[name])
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
    return RosRun(bag=bag, returncodes={n: p.returncode for n, p in procs.items()}, logs=logs)


#: the line each eaxle ROS process logs at its end: ``[node]: published /a=1, /b=2[; …]``
PUBLISHED = re.compile(r"\]: published (.*)$")


def published_counts(log: str) -> dict[str, int]:
    """Per topic, what the processes whose output ``log`` holds say they published (their last lines)."""
    counts: dict[str, int] = {}
    for line in log.splitlines():
        if (m := PUBLISHED.search(line)) is not None:
            for item in m.group(1).split(";")[0].split(", "):
                topic, _, n = item.partition("=")
                if n.isdigit():
                    counts[topic] = counts.get(topic, 0) + int(n)
    return counts


def in_loopback_namespace(script: str) -> list[str]:
    """argv running the bash ``script`` in a new loopback-only network namespace (``set -m``: jobs get
    their own process groups, so ``kill -INT`` reaches them)."""
    return ["unshare", "-n", "bash", "-c", f"set -m\n{LOOPBACK_NETNS}\n{script}"]


def stop(proc: subprocess.Popen[bytes], grace: float = 10.0) -> None:
    """SIGINT (what Ctrl-C sends) to the process group, then SIGTERM, then SIGKILL."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        if proc.poll() is not None:
            return
        os.killpg(proc.pid, sig)
        try:
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            continue
