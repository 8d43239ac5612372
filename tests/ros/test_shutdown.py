"""Every eaxle ROS 2 executable ends cleanly on SIGINT and SIGTERM, at any moment, and loses nothing.

The executables are what ``ros2 run`` and ``ros2 launch`` start (``install/<pkg>/lib/<pkg>/<exe>``).
A signal while they start (imports, parameters, ``rclpy.init``, waiting for subscribers) ends
each with status 0; a signal while the loop runs ends each with status 0 after it flushed: every
message a process says it published (its last log line) is in the bag. Bad parameters are one
line, status 2. After the plant ended the scenario, the others' SIGINT is :mod:`test_ros_graph`'s
and :mod:`test_launch`'s (every process exits 0 there).
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from eaxle_bringup import rosgraph, scenarios
from eaxle_bringup.closedloop import RunConfig

from .rosenv import ROOT, in_namespace
from .test_launch import assert_whole

INSTALL = ROOT / "ros2_ws" / "install"
#: (log name, package, executable) of every eaxle ROS 2 executable
EXECUTABLES = (
    ("sim", "eaxle_plant", "sim"),
    ("supervisor", "eaxle_supervisor", "supervisor"),
    ("allocator", "eaxle_tv", "allocator"),
    ("bridge", "eaxle_can", "bridge"),
    ("ecu", "eaxle_can", "ecu"),
    ("controller", "eaxle_bringup", "controller"),
)


def executable(pkg: str, exe: str) -> str:
    return str(INSTALL / pkg / "lib" / pkg / exe)


def prepared(tmp_path: Path, layout: str, via_can: bool, scenario: str = "straight_gentle") -> rosgraph.Prepared:
    cfg = RunConfig(scenario=scenarios.resolve(scenario), via_can=via_can)
    return rosgraph.prepare(cfg, tmp_path / "run", realtime=True, layout=layout)


def clean(log: str) -> bool:
    return "Traceback" not in log and "RCLError" not in log


def exits(stdout: str) -> dict[str, int]:
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^exit (\S+) (-?\d+)$", stdout, re.M)}


@pytest.mark.parametrize(("sig", "delay"), [("INT", 0.5), ("TERM", 2.0), ("INT", 6.0)])
def test_a_signal_while_starting_ends_every_executable_with_status_0(
    ros_ws: Path, tmp_path: Path, sig: str, delay: float
) -> None:
    """Each executable gets ``sig`` ``delay`` s after its start: importing, initializing or waiting for peers."""
    prep = prepared(tmp_path, "nodes", via_can=True)
    lines = []
    for name, pkg, exe in EXECUTABLES:
        lines.append(f"{shlex.quote(executable(pkg, exe))} --ros-args --params-file {prep.params} "
                     f"> {tmp_path}/{name}.log 2>&1 &\npid_{name}=$!")  # fmt: skip
    lines.append(f"sleep {delay}")
    lines += [f"kill -{sig} $pid_{name}" for name, _, _ in EXECUTABLES]
    lines += [f'wait $pid_{name}; echo "exit {name} $?"' for name, _, _ in EXECUTABLES]
    res = in_namespace("\n".join(lines), timeout=180)
    codes = exits(res.stdout)
    logs = {name: (tmp_path / f"{name}.log").read_text() for name, _, _ in EXECUTABLES}
    assert codes == {name: 0 for name, _, _ in EXECUTABLES}, (codes, logs, res.stderr[-2000:])
    for name, log in logs.items():
        assert clean(log), (name, log)


@pytest.mark.parametrize(
    ("layout", "via_can", "sig", "ros2_run"),
    [("nodes", True, "INT", True), ("controller", False, "TERM", False)],
)
def test_a_signal_while_running_flushes_everything_into_the_bag(
    ros_ws: Path, tmp_path: Path, layout: str, via_can: bool, sig: str, ros2_run: bool
) -> None:
    """The loop steps in real time; ``sig`` to every process ends each with 0 and the bag has all they published.

    ``ros2_run``: started through ``ros2 run`` and signalled as Ctrl-C does (the process group);
    else the executables themselves, as ``ros2 launch`` starts and stops them.
    """
    prep = prepared(tmp_path, layout, via_can)
    bag = tmp_path / "bag"
    lines = [f"{shlex.join(prep.record(bag))} > {tmp_path}/record.log 2>&1 &", "pid_record=$!"]
    for name in prep.nodes:
        argv = prep.ros_run(name)
        if not ros2_run:
            pkg, exe = rosgraph.EXECUTABLES[name]
            argv = [executable(pkg, exe), *argv[4:]]
        lines.append(f"{shlex.join(argv)} > {tmp_path}/{name}.log 2>&1 &\npid_{name}=$!")
    target = "-- -$pid_{}" if ros2_run else "$pid_{}"
    lines += [
        f"for i in $(seq 600); do grep -q 'stepping' {tmp_path}/sim.log && break; sleep 0.2; done",
        "sleep 2",
        *[f"kill -{sig} {target.format(name)}" for name in prep.nodes],
        *[f'wait $pid_{name}; echo "exit {name} $?"' for name in prep.nodes],
        "sleep 1",
        "kill -INT $pid_record; wait $pid_record",
    ]
    res = in_namespace("\n".join(lines), timeout=300)
    codes = exits(res.stdout)
    logs = {name: (tmp_path / f"{name}.log").read_text() for name in prep.nodes}
    assert codes == dict.fromkeys(prep.nodes, 0), (codes, {n: log[-2000:] for n, log in logs.items()})
    assert "stepping" in logs["sim"]
    for name, log in logs.items():
        assert clean(log), (name, log[-3000:])
    said = {name: rosgraph.published_counts(log) for name, log in logs.items()}
    assert said["sim"].get("/eaxle/axle_state", 0) > 50  # it stepped (slowly on a loaded machine)
    in_bag = assert_whole(bag)  # metadata.yaml, the MCAP summary and a full read agree
    total: dict[str, int] = {}
    for counts in said.values():
        for topic, n in counts.items():
            total[topic] = total.get(topic, 0) + n
    recorded = {topic: n for topic, n in total.items() if topic in prep.topics}
    assert recorded and {topic: in_bag.get(topic, 0) for topic in recorded} == recorded


@pytest.mark.parametrize(
    ("name", "args", "expected"),
    [
        ("sim", ["--ros-args", "--params-file", "/nonexistent/params.yaml"], "/nonexistent/params.yaml"),
        ("controller", ["--ros-args", "--params-file", "{bad}"], "bad.yaml"),
        ("allocator", ["--ros-args", "-p", "mode_timeout:=-1.0"], "mode_timeout"),
        ("supervisor", ["--ros-args", "-p", "forced_mode:=3C"], "forced_mode"),
        ("bridge", ["--ros-args", "-p", "no_such_parameter:=1"], "no_such_parameter"),
        ("ecu", ["--ros-args", "-p", "motor_temperature:=[1"], "motor_temperature"),
        ("controller", ["--nodes", "allocator,plant"], "--nodes"),
    ],
)
def test_bad_parameters_are_one_line_with_status_2(
    ros_ws: Path, tmp_path: Path, name: str, args: list[str], expected: str
) -> None:
    """A missing or malformed parameter file, a value out of range or of no choice, an unknown name."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("allocator:\n  ros__parameters:\n    yaw: [unclosed\n")
    pkg, exe = next((p, e) for n, p, e in EXECUTABLES if n == name)
    cmd = shlex.join([executable(pkg, exe), *(a.format(bad=bad) for a in args)])
    res = in_namespace(f'{cmd}; echo "exit $?"', timeout=120)
    assert res.stdout.strip().endswith("exit 2"), res.stdout + res.stderr
    errors = [line for line in res.stderr.splitlines() if line.strip()]
    assert len(errors) == 1, res.stderr
    assert errors[0].startswith(f"{name}: error: ") and expected in errors[0], errors[0]
