"""``eaxle run`` stopped the way processes really die: SIGINT/SIGTERM to its whole group, SIGKILL.

Each test starts ``eaxle run`` in a process group of its own (as a shell job, systemd unit or
container is) and signals the group at one point of the run: during start-up (imports, building
the graph), as the run begins, or in the middle of it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader

from eaxle_bringup.cli import main
from eaxle_runtime import bagmeta

EAXLE = [sys.executable, "-m", "eaxle_bringup.cli"]
RUN = ["run", "scenario2_80kmh_5deg", "--mode", "2A", "--clutch", "C1", "--realtime"]
NS = 1_000_000_000


def start(bag: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [*EAXLE, *RUN, "--record", str(bag)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def wait_for(proc: subprocess.Popen[str], bag: Path, when: str) -> None:
    """Return at the point ``when`` of the run."""
    if when == "start-up":
        time.sleep(0.5)  # importing the commands, numba's cache, building the graph
        return
    assert proc.stderr is not None
    line = proc.stderr.readline()  # printed once the graph is built, just before it runs
    assert line.startswith("eaxle run scenario2_80kmh_5deg: mode 2A"), line
    if when == "as it begins":
        return
    assert when == "mid-run"
    (mcap_file,) = bag.glob("*.mcap")
    deadline = time.monotonic() + 60
    while mcap_file.stat().st_size < 1_300_000:  # ≈ 1 s of simulated time
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.05)


def communicate(proc: subprocess.Popen[str]) -> tuple[str, str]:
    out, err = proc.communicate(timeout=300)
    return out, err


def assert_whole(bag: Path) -> dict[str, int]:
    """The bag opens in rosbags and mcap's seeking reader, with metadata.yaml counts equal to both."""
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f, validate_crcs=True).get_summary()
    assert summary is not None and summary.statistics is not None
    assert sum(counts.values()) == summary.statistics.message_count
    info = bagmeta.read(bag)
    assert {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]} == counts
    return counts


@pytest.mark.parametrize("when", ["start-up", "as it begins", "mid-run"])
def test_sigterm_to_the_group_ends_like_ctrl_c(tmp_path: Path, when: str) -> None:
    bag = tmp_path / "run"
    proc = start(bag)
    wait_for(proc, bag, when)
    os.killpg(proc.pid, signal.SIGTERM)
    out, err = communicate(proc)
    assert "Traceback" not in err, err
    if when == "start-up" and proc.returncode == -signal.SIGTERM:
        # still in Python's own start-up: the default action, status 143 to the shell, nothing written
        assert not bag.exists()
        return
    assert proc.returncode == 143, err
    if not bag.exists():
        assert when == "start-up"
        return
    counts = assert_whole(bag)
    if when == "mid-run":
        assert "stopped by SIGTERM: the bag holds the run up to the signal" in err
        assert counts["/eaxle/axle_state"] >= 700
        custom = bagmeta.read(bag)["custom_data"]
        assert (custom["eaxle.scenario"], custom["eaxle.mode"]) == ("scenario2_80kmh_5deg", "2A")
        assert "Runs" in out and (bag / "metrics.json").exists()
    else:  # before the graph ran (the CLI's handler) or in its first instants (the graph's)
        assert err.rstrip().endswith("eaxle run: terminated") or "stopped by SIGTERM" in err, err


def test_sigint_to_the_group_mid_run(tmp_path: Path) -> None:
    bag = tmp_path / "run"
    proc = start(bag)
    wait_for(proc, bag, "mid-run")
    os.killpg(proc.pid, signal.SIGINT)
    _, err = communicate(proc)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert "stopped by SIGINT" in err
    assert_whole(bag)


@pytest.mark.parametrize("when", ["as it begins", "mid-run"])
def test_a_run_killed_outright_is_recovered_and_analysed(
    tmp_path: Path, when: str, capsys: pytest.CaptureFixture[str]
) -> None:
    bag = tmp_path / "run"
    proc = start(bag)
    wait_for(proc, bag, when)
    os.killpg(proc.pid, signal.SIGKILL)
    communicate(proc)
    assert proc.returncode == -signal.SIGKILL
    assert not (bag / "metadata.yaml").exists()

    assert main(["bag", "info", str(bag)]) == 0
    assert "run information: eaxle.scenario=scenario2_80kmh_5deg" in capsys.readouterr().out
    status = main(["bag", "recover", str(bag)])
    counts = assert_whole(bag)
    assert status == (0 if sum(counts.values()) else 1)
    custom = bagmeta.read(bag)["custom_data"]
    asked = (custom["eaxle.scenario"], custom["eaxle.mode"], custom["eaxle.clutch"])
    assert asked == ("scenario2_80kmh_5deg", "2A", "C1")
    assert "eaxle.parameters" in custom
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:  # an independent reader and decoder
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        stamps = [
            int(m.header.stamp.sec) * NS + int(m.header.stamp.nanosec)
            for _, _, _, m in reader.iter_decoded_messages(topics=["/eaxle/axle_state"])
        ]
    assert stamps == sorted(stamps) and len(stamps) == counts["/eaxle/axle_state"]
    if when == "mid-run":
        assert len(stamps) >= 700

    out = tmp_path / "analysis"
    status = main(["analyze", str(bag), "--out", str(out), "--quiet", "--no-modal"])
    assert status == 1  # the window t ∈ [24, 28] s was never reached
    doc = json.loads((out / "metrics.json").read_text())
    (run,) = doc["runs"]
    assert run["scenario"] == "scenario2_80kmh_5deg" and run["truncated"] is None
    if stamps:
        assert run["metrics"]["envelope"] is not None and run["timeline"]
    # killed within its first chunk: no message at all; later: none in the window yet
    reason = "holds no /eaxle/tv_status sample" if stamps else "the bag has no topic /eaxle/tv_status"
    assert any(reason in e for e in run["errors"]), run["errors"]
