"""``eaxle run --via-can``: allocator → bridge → bus → ECU emulator → plant keeps the paper's trends."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from rosbags.rosbag2 import Reader

from eaxle_analysis.analyze import evaluate_runs
from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_runtime.interface import AXLE_CMD, CAN_FEEDBACK, CAN_RX, ECU_AXLE_CMD
from eaxle_runtime.msgs import message_types

TYPES = message_types()


def via_can(path: Path, scenario: str, mode: str, clutch: str | None = None) -> Path:
    cfg = RunConfig(scenario=scenarios.resolve(scenario), mode=mode, clutch=clutch, record=path, via_can=True)
    graph, _ = build(cfg)
    with graph:
        graph.run()
    return path


def by_stamp(bag: Path, topic: str) -> dict[int, Any]:
    out = {}
    with Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic == topic:
                msg: Any = TYPES.store.deserialize_cdr(raw, conn.msgtype)
                out[msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec] = msg
    return out


@pytest.fixture(scope="module")
def scenario_1(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("via_can")
    return via_can(root / "m1", "scenario1_split_mu", "1"), via_can(root / "m2b", "scenario1_split_mu", "2B", "C1")


def test_scenario_1_trends_hold_through_the_codec(scenario_1: tuple[Path, Path]) -> None:
    ev = evaluate_runs(list(scenario_1))
    assert ev.errors == []
    e1, e2 = (r.metrics.escape for r in ev.results if r.metrics is not None)
    assert e1 is not None and e2 is not None
    assert e1.peak_high_mu_ratio == pytest.approx(1.0, abs=0.05)
    assert 2.4 <= e2.peak_high_mu_ratio <= 3.2
    assert e1.escape_time is not None and e2.escape_time is not None
    assert e1.escape_time >= 1.8 * e2.escape_time


def test_the_plant_runs_on_what_the_ecus_decoded(scenario_1: tuple[Path, Path]) -> None:
    """The ECUs' commands are the allocator's within the DBC resolution (0.001 N·m, 0.125 N).

    Motor setpoints go every 1 ms, clutch setpoints every 5 ms (the DBC's cycle times). What the
    ECUs realize is stamped with the step whose setpoint frame it decoded (the bridge sends it in
    that step, the plant applies it in the next): the motor torques are the allocator's of the same
    stamp, and the clutch command the ECU holds is one the allocator gave within the last 6 ms.
    """
    bag = scenario_1[1]
    asked = by_stamp(bag, AXLE_CMD.name)
    realized = by_stamp(bag, ECU_AXLE_CMD.name)
    assert len(realized) > 300
    matched = 0
    for stamp, got in realized.items():
        sent = asked.get(stamp)  # the setpoint frame of this step
        if sent is None:
            continue
        assert got.motor_torque_left == pytest.approx(sent.motor_torque_left, abs=0.0005 + 1e-12)
        assert got.motor_torque_right == pytest.approx(sent.motor_torque_right, abs=0.0005 + 1e-12)
        recent = [asked[s] for s in range(stamp - 5_000_000, stamp + 1, 1_000_000) if s in asked]
        assert any(abs(got.clutch_normal_force_c1 - c.clutch_normal_force_c1) <= 0.0625 + 1e-9 for c in recent)
        assert any(got.clutch_lock_c1 == c.clutch_lock_c1 for c in recent)
        matched += 1
    assert matched > 300
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts[CAN_RX.name] > 0  # the ECUs answered
    assert counts[CAN_FEEDBACK.name] > 0
