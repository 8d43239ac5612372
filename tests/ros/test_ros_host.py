"""The rclpy host under ROS 2 Jazzy: rosidl hashes, clock source, lockstep, parameter descriptors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rosbags.rosbag2 import Reader

from eaxle_runtime.msgs import message_types

from .rosenv import ROOT, in_namespace

HERE = Path(__file__).parent


def test_rosidl_hashes_equal_ours(ros_ws: Path) -> None:
    """The RIHS01 hashes rosidl writes into share/eaxle_msgs equal the rosbags-generated ones."""
    share = ROOT / "ros2_ws" / "install" / "eaxle_msgs" / "share" / "eaxle_msgs"
    types = message_types()
    theirs = {}
    for f in share.glob("*/*.json"):
        for entry in json.loads(f.read_text())["type_hashes"]:
            theirs[entry["type_name"]] = entry["hash_string"]
    for name in types.own_types():
        assert theirs[name] == types.hash(name), name


def run_pair(tmp_path: Path, rate: float = 0.0) -> tuple[list[int], list[int], list[tuple[str, int]]]:
    """Tick (clock source, lockstep on /answer, ``rate`` × real time) and Answer in two processes, recorded."""
    bag = tmp_path / "bag"
    params = tmp_path / "clock.yaml"
    params.write_text(
        "tick:\n  ros__parameters:\n    clock:\n"
        f"      rate: {rate}\n      lockstep: true\n"
        '      lockstep_topics: ["/answer=std_msgs/msg/Header"]\n'
        "      wait_for_subscribers: 2\n"
    )
    script = f"""
python3 {HERE}/ros_nodes.py answer &
answer=$!
ros2 bag record -s mcap -o {bag} /tick /answer /clock > {tmp_path}/record.log 2>&1 &
record=$!
sleep 2
python3 {HERE}/ros_nodes.py tick --ros-args --params-file {params}
sleep 1
kill -INT $record $answer
wait $record
"""
    res = in_namespace(script, timeout=180)
    assert (bag / "metadata.yaml").exists(), res.stderr[-3000:]
    ticks: list[int] = []
    answers: list[int] = []
    order: list[tuple[str, int]] = []
    types = message_types()
    with Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic == "/clock":
                continue
            msg: Any = types.store.deserialize_cdr(raw, conn.msgtype)
            stamp = msg.stamp.sec * 1_000_000_000 + msg.stamp.nanosec
            (ticks if conn.topic == "/tick" else answers).append(stamp)
            order.append((conn.topic, stamp))
    return ticks, answers, order


def test_clock_source_steps_in_lockstep(ros_ws: Path, tmp_path: Path) -> None:
    """200 steps of 1 ms simulated time as fast as the slow answerer allows, none skipped or overtaken."""
    ticks, answers, order = run_pair(tmp_path)
    assert ticks == [k * 1_000_000 for k in range(1, 201)]
    assert answers == ticks  # every step answered
    for k in range(1, 200):  # the clock source never ran ahead of an answer
        assert order.index(("/answer", k * 1_000_000)) < order.index(("/tick", (k + 1) * 1_000_000))


def test_real_time_starts_once_the_first_step_is_answered(ros_ws: Path, tmp_path: Path) -> None:
    """In real time the first step's answer is awaited (the loop's handshake), later ones only until their deadline.

    The answerer takes 2 ms a step against 1 ms steps: every later step's deadline passes before its
    answer, yet the first answer comes before the second step.
    """
    ticks, answers, order = run_pair(tmp_path, rate=1.0)
    assert ticks == [k * 1_000_000 for k in range(1, 201)]
    assert order.index(("/answer", 1_000_000)) < order.index(("/tick", 2_000_000))
    late = [k for k in answers[1:-1] if order.index(("/answer", k)) > order.index(("/tick", k + 1_000_000))]
    assert late, "no step went ahead of its answer: the deadline policy did not act"


def test_parameters_have_descriptors_and_ranges(ros_ws: Path) -> None:
    script = f"""
python3 {HERE}/ros_nodes.py tick --ros-args -p steps:=100000000 -p clock.rate:=1.0 &
tick=$!
for i in $(seq 50); do ros2 param get /tick period > /dev/null 2>&1 && break; sleep 0.2; done
echo "== describe"; ros2 param describe /tick period
echo "== get"; ros2 param get /tick steps
echo "== set"; ros2 param set /tick period 5.0
kill -INT $tick; wait $tick
"""
    res = in_namespace(script, timeout=120)
    out = res.stdout
    assert "Description: step period [s]" in out, out + res.stderr
    assert "Min value: 0.0001" in out
    assert "Max value: 1.0" in out
    assert "Integer value is: 100000000" in out
    assert "Setting parameter failed" in out + res.stderr  # 5.0 s is outside the declared range


def test_a_parameter_the_node_does_not_declare_is_refused(ros_ws: Path) -> None:
    """As in the embedded graph: a value given to the node by name that it has no parameter for."""
    res = in_namespace(f"python3 {HERE}/ros_nodes.py tick --ros-args -p stpes:=10; echo \"exit $?\"", timeout=60)
    assert "exit 2" in res.stdout, res.stdout + res.stderr
    assert "node 'tick' has no parameter 'stpes'" in res.stdout + res.stderr


def test_the_parameters_rclpy_declares_itself_are_accepted(ros_ws: Path) -> None:
    """``use_sim_time`` (as controller.launch.py gives it) is rclpy's own parameter, not an unknown one."""
    script = f"timeout -s INT 5 python3 {HERE}/ros_nodes.py answer --ros-args -p use_sim_time:=false; echo \"exit $?\""
    res = in_namespace(script, timeout=60)
    assert "exit 124" in res.stdout, res.stdout + res.stderr  # ran until stopped
    assert "has no parameter" not in res.stdout + res.stderr
