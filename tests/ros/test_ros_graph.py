"""The closed loop as ROS 2 processes (``eaxle graph --ros``) reproduces the embedded run.

The plant steps in lockstep with the allocator, so the two runs share their schedule: every step
is in both bags, nothing lost, and the metrics agree. Bit equality is not asserted: the supervisor's
ModeState comes from another process than the plant's AxleState, and which of the two reaches the
allocator first is up to DDS (a mode change can take effect one 1 ms step later under ROS, and the
scenario may then end a step earlier or later). In the controller layout the supervisor and the
allocator share one process and its in-process FIFO order, so the steps are the embedded run's.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from rosbags.rosbag2 import Reader

from eaxle_analysis.analyze import evaluate_runs
from eaxle_bringup import scenarios
from eaxle_bringup.closedloop import RunConfig, build
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE, DRIVER_INPUT, VEHICLE_STATE
from eaxle_runtime.msgs import message_types

from .rosenv import in_namespace

TYPES = message_types()
MS = 1_000_000
COMPARED = tuple(spec.name for spec in (AXLE_STATE, VEHICLE_STATE, DRIVER_INPUT, AXLE_CMD))


def by_stamp(bag: Path, topic: str) -> dict[int, Any]:
    out = {}
    with Reader(bag) as reader:
        for conn, _, raw in reader.messages():
            if conn.topic == topic:
                msg: Any = TYPES.store.deserialize_cdr(raw, conn.msgtype)
                out[msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec] = msg
    return out


@pytest.mark.parametrize("layout", ["nodes", "controller"])
def test_ros_processes_reproduce_the_embedded_run(ros_ws: Path, tmp_path: Path, layout: str) -> None:
    """Scenario I in Mode 2B (C1): the plant steps in lockstep with the allocator in both hosts.

    ``controller``: supervisor, allocator and bridge in one ``controller`` process beside the plant.
    """
    embedded = tmp_path / "embedded"
    cfg = RunConfig(scenario=scenarios.resolve("scenario1_split_mu"), mode="2B", clutch="C1", record=embedded,
                    overrides={"allocator.report_solve_time": False})  # fmt: skip
    graph, _ = build(cfg)
    with graph:
        graph.run(until=3.0)
    out = tmp_path / "ros"
    res = in_namespace(
        f"ros2 run eaxle_bringup eaxle graph scenario1_split_mu --ros --layout {layout} --mode 2B --clutch C1 "
        f"--out {out} --set allocator.report_solve_time=false",
        timeout=300,
    )
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-3000:]
    for topic in COMPARED:
        ours, theirs = by_stamp(embedded, topic), by_stamp(out / "bag", topic)
        assert len(ours) > 300
        steps = sorted(theirs)
        assert steps == [k * MS for k in range(1, len(steps) + 1)], topic  # every step from the first, none lost
        if layout == "controller":  # supervisor and allocator in one process: the embedded order exactly
            assert theirs.keys() == ours.keys(), topic
        else:  # a mode change one step later can move the step that reaches the stop speed
            assert abs(len(theirs) - len(ours)) <= 2, topic
    ev = evaluate_runs([embedded, out / "bag"])
    assert ev.errors == []
    e_embedded, e_ros = (r.metrics.escape for r in ev.results if r.metrics is not None)
    assert e_embedded is not None and e_ros is not None
    assert e_ros.peak_high_mu_ratio == pytest.approx(e_embedded.peak_high_mu_ratio, rel=0.02)
    assert e_embedded.escape_time is not None and e_ros.escape_time is not None
    assert e_ros.escape_time == pytest.approx(e_embedded.escape_time, abs=0.003)
    info = (out / "bag" / "metadata.yaml").read_text()
    assert "eaxle.scenario: scenario1_split_mu" in info
