"""Replay and export of a recorded run's frames."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path
from typing import Any, ClassVar

import can
import pytest

from eaxle_can.bridge_node import BridgeNode
from eaxle_can.codec import FrameCodec
from eaxle_can.dbc import BRIDGE_NODE, BusSpec
from eaxle_can.replay import ReplaySummary, export, main, read_frames, replay, scaled
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_CMD
from eaxle_runtime.recorder import Recorder

RUN = 0.05  # s of recorded run


class Ramp:
    """Publishes a torque ramp 0.1 N·m per ms on both motors."""

    NAME: ClassVar[str] = "ramp"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.host = host
        self.pub = AXLE_CMD.advertise(host)
        host.create_timer(0.001, self.tick)

    def tick(self) -> None:
        torque = round(self.host.now_ns() / 1e7, 3)
        self.pub.publish(self.pub.msg_type(motor_torque_left=torque, motor_torque_right=torque))

    def close(self) -> None:
        pass


@pytest.fixture(scope="module")
def run_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A recorded run of the bridge (no bus: frames mirrored only)."""
    bag = tmp_path_factory.mktemp("run") / "bag"
    with Graph(overrides={"bridge.interface": "none"}) as g:
        Recorder(bag, g.types).attach(g)
        g.add(Ramp)
        g.add(BridgeNode)
        g.run(until=RUN)
    return bag


def test_the_bag_holds_every_frame_with_its_timing(run_bag: Path, bus: BusSpec) -> None:
    frames = read_frames(run_bag).messages
    assert len(frames) == sum(round(RUN / f.cycle_time) for f in bus.sent_by(BRIDGE_NODE))
    left = [m for m in frames if m.arbitration_id == bus.frame("MotorSetpointsLeft").frame_id]
    assert [round(m.timestamp, 6) for m in left[:3]] == [0.001, 0.002, 0.003]
    codec = FrameCodec(bus.frame("MotorSetpointsLeft"))
    # the ramp, 0.1 N·m per ms: the bridge (added after the ramp) sends each instant's command
    assert [codec.decode_map(m.data)["TorqueCommand"] for m in left[:3]] == [0.1, 0.2, 0.3]


@pytest.mark.parametrize("suffix", [".log", ".asc", ".blf"])
def test_export_writes_what_python_can_reads_back(run_bag: Path, tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"run{suffix}"
    assert export(read_frames(run_bag).messages, out) > 0
    expected = read_frames(run_bag).messages
    back = list(can.LogReader(str(out)))
    assert [(m.arbitration_id, bytes(m.data)) for m in back] == [(m.arbitration_id, bytes(m.data)) for m in expected]
    assert [round(m.timestamp - back[0].timestamp, 5) for m in back] == [
        round(m.timestamp - expected[0].timestamp, 5) for m in expected
    ]


def test_replay_sends_every_frame_in_order(run_bag: Path) -> None:
    tx = can.Bus(interface="virtual", channel="eaxle-replay-test")
    rx = can.Bus(interface="virtual", channel="eaxle-replay-test")
    try:
        summary = replay(tx, scaled(read_frames(run_bag).messages, 5.0))
        received = []
        while (msg := rx.recv(timeout=0.0)) is not None:
            received.append((msg.arbitration_id, bytes(msg.data)))
    finally:
        tx.shutdown()
        rx.shutdown()
    expected = [(m.arbitration_id, bytes(m.data)) for m in read_frames(run_bag).messages]
    assert received == expected
    assert summary.frames == len(expected) and len(summary.errors) == len(expected)


def test_the_timing_summary() -> None:
    s = ReplaySummary(frames=4, duration=1.0, errors=(0.004, 0.001, 0.002, 0.003))
    assert (s.percentile(0.5), s.percentile(0.99), s.percentile(1.0)) == (0.002, 0.004, 0.004)
    assert "p99 4.000 ms" in s.text()


def test_scaling_compresses_the_time_axis() -> None:
    msgs = [can.Message(timestamp=t) for t in (10.0, 10.5, 12.0)]
    assert [m.timestamp for m in scaled(msgs, 2.0)] == [10.0, 10.25, 11.0]


def test_export_command_line(run_bag: Path, tmp_path: Path, capsys: Any) -> None:
    assert main(["export", str(run_bag), str(tmp_path / "x.log")]) == 0
    assert "frames written" in capsys.readouterr().out


def test_a_bag_without_frames_is_an_error(tmp_path: Path) -> None:
    bag = tmp_path / "empty"
    with Graph() as g:
        Recorder(bag, g.types).attach(g)
        string = g.types.store.types["std_msgs/msg/String"]  # a type the graph's nodes do not use
        g.publish("/other", string(data="x"))
    with pytest.raises(ValueError, match="no can_msgs/msg/Frame"):
        read_frames(bag)


@pytest.mark.skipif(shutil.which("log2asc") is None, reason="can-utils' log2asc is not installed (Debian: can-utils)")
def test_can_utils_log2asc_converts_the_candump_log(run_bag: Path, tmp_path: Path) -> None:
    log, asc = tmp_path / "run.log", tmp_path / "run.asc"
    export(read_frames(run_bag).messages, log)
    subprocess.run(["log2asc", "-I", str(log), "-O", str(asc), "vcan0"], check=True)
    back = [(m.arbitration_id, bytes(m.data)) for m in can.LogReader(str(asc))]
    assert back == [(m.arbitration_id, bytes(m.data)) for m in read_frames(run_bag).messages]
