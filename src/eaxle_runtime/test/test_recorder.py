"""The rosbag2 MCAP recorder: complete, valid, readable by rosbags and independently by mcap; crash-safe."""

from __future__ import annotations

import errno
import os
import signal
import struct
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Message, Metadata
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader

from eaxle_runtime import mcapwriter
from eaxle_runtime.graph import CallbackError, Graph, RunResult
from eaxle_runtime.messages import Clock, Time
from eaxle_runtime.recorder import Recorder, RecorderError

from .nodes import Echo, Failing, Server, Ticker

CLOCK = "rosgraph_msgs/msg/Clock"  # the wire-level type name the bag must carry

SCRIPT = Path(__file__).with_name("record_until_signal.py")
NS = 1_000_000_000


def recorded_graph(bag: Path, overrides: dict[str, Any] | None = None) -> tuple[Graph, Recorder]:
    g = Graph(overrides=overrides)
    rec = Recorder(bag, g.types)
    rec.attach(g)
    return g, rec


def record_run(
    bag: Path,
    overrides: dict[str, Any],
    until: float,
    nodes: tuple[type, ...] = (Ticker, Echo),
    custom: dict[str, str] | None = None,
) -> tuple[Graph, Recorder, RunResult]:
    """Record ``nodes`` for ``until`` s into ``bag`` (with ``custom`` data), the graph closed (the bag finalized)."""
    g, rec = recorded_graph(bag, overrides)
    for key, value in (custom or {}).items():
        rec.set_custom_data(key, value)
    with g:
        for node in nodes:
            g.add(node)
        result = g.run(until=until)
    return g, rec, result


def killed_recording(bag: Path, kill_at: float) -> None:
    """record_until_signal.py's recording, its process group SIGKILLed at simulated time ``kill_at``."""
    res = subprocess.run(
        [sys.executable, str(SCRIPT), str(bag), "--kill-at", str(kill_at)],
        capture_output=True,
        text=True,
        timeout=120,
        start_new_session=True,
    )
    assert res.returncode == -signal.SIGKILL, res.stderr


def stamp_ns(msg: Any) -> int:
    return int(msg.clock.sec) * NS + int(msg.clock.nanosec)


def readable_records(mcap_file: Path) -> Iterator[Any]:
    """The records of an MCAP file from its start, as far as they are whole (a cut file ends early)."""
    with mcap_file.open("rb") as f:
        try:
            yield from StreamReader(f, validate_crcs=True).records
        except (McapError, EOFError, ValueError):
            return


def test_closing_the_recorder_leaves_the_other_sinks(tmp_path: Path) -> None:
    g, rec = recorded_graph(tmp_path / "bag", {})
    live: list[int] = []
    with g:
        g.add(Ticker)
        g.topics["/a"].add_sink(lambda t_ns, msg: live.append(t_ns))  # after the recorder's, as a live view
        g.run(until=0.004)
        rec.close()
        g.run(until=0.006)
    assert live == [2_000_000, 4_000_000, 6_000_000]
    assert [(c.published, c.recorded) for c in rec.counts if c.topic == "/a"] == [(2, 2)]


def test_every_message_is_recorded_and_readable(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g, rec, result = record_run(bag, {"ticker.period": 0.0001, "ticker.count": 5}, 1.0, (Ticker, Echo, Server))
    assert result.published == {"/a": 50_000, "/b": 50_000, "/announce": 1}
    counts = {c.topic: c.recorded for c in rec.counts}
    assert counts == result.published  # ≥ 100 000 messages, none lost
    assert "published == recorded" in rec.summary()

    with Reader(bag) as reader:  # rosbags
        assert {c.topic: c.msgcount for c in reader.connections} == result.published
        conn_a = next(c for c in reader.connections if c.topic == "/a")
        stamps = [t for _, t, _ in reader.messages(connections=[conn_a])]
        assert stamps[:5] == [100_000] * 5  # sim time, first tick at one period
        assert stamps[-1] == 1_000_000_000
        for c, t, raw in reader.messages(connections=[conn_a]):
            assert stamp_ns(g.types.store.deserialize_cdr(raw, c.msgtype)) == t
            break

    (mcap_file,) = bag.glob("*.mcap")  # independent reader and decoder
    with mcap_file.open("rb") as f:
        mcap = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = mcap.get_summary()
        assert summary is not None
        schemas = {s.name: s for s in summary.schemas.values()}
        assert schemas[CLOCK].encoding == "ros2msg"
        assert {ch.message_encoding for ch in summary.channels.values()} == {"cdr"}
        n = 0
        for _, channel, message, decoded in mcap.iter_decoded_messages(topics=["/b"]):
            assert channel.topic == "/b"
            assert stamp_ns(decoded) == message.log_time
            n += 1
        assert n == 50_000


def test_metadata_is_rosbag2_version_9(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g, _ = recorded_graph(bag)
    with g:
        g.add(Ticker)
        g.add(Server)
        g.run(until=0.01)
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9
    assert info["storage_identifier"] == "mcap"
    topics = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in info["topics_with_message_count"]}
    assert topics["/a"]["type"] == CLOCK
    assert topics["/a"]["serialization_format"] == "cdr"
    assert topics["/a"]["type_description_hash"] == g.types.hash(CLOCK)
    qos_a = topics["/a"]["offered_qos_profiles"][0]
    assert (qos_a["reliability"], qos_a["durability"], qos_a["depth"]) == ("reliable", "volatile", 100)
    qos_latched = topics["/announce"]["offered_qos_profiles"][0]
    assert (qos_latched["durability"], qos_latched["depth"]) == ("transient_local", 1)


def test_custom_data_reaches_metadata(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g, rec = recorded_graph(bag)
    rec.set_custom_data("eaxle.scenario", "scenario1_split_mu")
    with pytest.raises(RecorderError, match="must be a string"):
        rec.set_custom_data("eaxle.count", 3)  # type: ignore[arg-type]
    with g:
        g.add(Ticker)
        g.run(until=0.01)
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"] == {"eaxle.scenario": "scenario1_split_mu"}


def test_refuses_to_overwrite(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g, _ = recorded_graph(bag)
    with g:
        g.add(Ticker)
        g.run(until=0.01)
    with pytest.raises(RecorderError, match="refusing to overwrite"):
        Recorder(bag, g.types)
    Recorder(bag, g.types, overwrite=True).close()
    with Reader(bag) as reader:
        assert reader.message_count == 0
    plain = tmp_path / "notes"
    plain.mkdir()
    (plain / "todo.txt").write_text("keep me")
    with pytest.raises(RecorderError, match="not a rosbag2 bag folder"):
        Recorder(plain, g.types, overwrite=True)
    assert (plain / "todo.txt").exists()


def test_an_empty_folder_is_used_and_a_killed_bag_replaced_with_overwrite(tmp_path: Path) -> None:
    empty = tmp_path / "made_beforehand"
    empty.mkdir()
    Recorder(empty, Graph().types).close()  # no overwrite needed
    assert (empty / "metadata.yaml").exists()
    (empty / "metadata.yaml").unlink()  # what a killed recording leaves: the .mcap alone
    with pytest.raises(RecorderError, match="refusing to overwrite"):
        Recorder(empty, Graph().types)
    Recorder(empty, Graph().types, overwrite=True).close()
    assert (empty / "metadata.yaml").exists()


def test_bag_is_finalized_after_a_node_error(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g, rec = recorded_graph(bag, {"ticker.period": 0.001})
    g.add(Ticker)
    g.add(Echo)
    g.run(until=0.01)
    g.add(Failing)
    with pytest.raises(CallbackError), g:
        g.run(until=1.0)
    with Reader(bag) as reader:
        assert reader.message_count == sum(c.recorded for c in rec.counts)
        assert {c.topic: c.msgcount for c in reader.connections} == {"/a": 11, "/b": 11}


def test_a_message_that_cannot_be_serialized_stops_the_run_and_the_others_are_kept(tmp_path: Path) -> None:
    """Serialized with its chunk, a bad value stops the run at that chunk, named; the bag holds the rest."""
    bag = tmp_path / "bag"
    g, _ = recorded_graph(bag, {"ticker.period": 0.001})
    g.add(Ticker)
    g.run(until=0.01)
    g.publish("/a", Clock(clock=Time(sec=2**40)))  # beyond CDR's int32 seconds
    with pytest.raises(CallbackError, match=r"node 'ticker'.*cannot serialize the /a message at t = 10000000 ns"):
        g.run(until=1.0)
    assert g.now_ns == Recorder.FLUSH_NS  # the first chunk's deadline: the run stopped there
    with pytest.raises(RecorderError, match=r"messages lost: /a published 51 recorded 50 in bag 50 \(cannot serialize"):
        g.close()
    with Reader(bag) as reader:
        stamps = [stamp_ns(g.types.store.deserialize_cdr(raw, c.msgtype)) for c, _, raw in reader.messages()]
    assert stamps == [k * 1_000_000 for k in range(1, 51)]


def test_only_the_given_topics(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    g = Graph()
    rec = Recorder(bag, g.types, topics=["/b"])
    rec.attach(g)
    with g:
        g.add(Ticker)
        g.add(Echo)
        g.run(until=0.01)
    assert [c.topic for c in rec.counts] == ["/b"]


@pytest.mark.parametrize("group", [False, True], ids=["process", "process group"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_bag_is_finalized_on_a_signal(tmp_path: Path, sig: signal.Signals, group: bool) -> None:
    """A signal to the process, or to its whole group as `timeout`, systemd and `docker stop` send it."""
    bag = tmp_path / "bag"
    proc = subprocess.Popen(
        [sys.executable, str(SCRIPT), str(bag)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "recording"
    if group:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert "Traceback" not in err
    assert f"received {sig.name}" in out
    assert f"signal {sig.name}" in out  # RunResult names the signal that ended the run
    assert "published == recorded" in out
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        stamps = [t for c, t, _ in reader.messages() if c.topic == "/a"]
        assert counts["/a"] == counts["/b"] == len(stamps) >= 50
        assert stamps == sorted(stamps)
        assert stamps[-1] < 3600 * NS
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["custom_data"] == {"test.run": "killed-bag"}


def test_bag_is_finalized_when_the_program_dies_of_an_error(tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    res = subprocess.run([sys.executable, str(SCRIPT), str(bag), "--crash"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 1
    assert "crash without closing the graph" in res.stderr
    with Reader(bag) as reader:
        assert reader.message_count == 200  # /a and /b, 100 each


@pytest.mark.parametrize("kill_at", [0.0005, 0.0125, 0.3, 1.2345, 2.5])
def test_sigkill_loses_at_most_100_ms_and_keeps_the_run_information(tmp_path: Path, kill_at: float) -> None:
    """SIGKILL to the whole group at simulated time ``kill_at``: the file holds the run up to 100 ms before."""
    bag = tmp_path / "bag"
    killed_recording(bag, kill_at)
    assert not (bag / "metadata.yaml").exists()  # killed outright: nothing was finalized
    (mcap_file,) = bag.glob("*.mcap")
    records = list(readable_records(mcap_file))
    custom = [r.metadata for r in records if isinstance(r, Metadata) and r.name == "custom_data"]
    assert custom == [{"test.run": "killed-bag"}]  # the cut file still says what it is
    by_channel: dict[int, list[int]] = {}
    for r in records:
        if isinstance(r, Message):
            by_channel.setdefault(r.channel_id, []).append(r.log_time)
    stamps_a = by_channel.get(1, [])
    last = max(stamps_a, default=0)
    assert kill_at * NS - last <= Recorder.FLUSH_NS + 1_000_000 <= 100_000_000  # ≤ 51 ms lost
    assert stamps_a == list(range(1_000_000, last + 1, 1_000_000))  # every tick up to there, in order
    assert all(t <= kill_at * NS for ts in by_channel.values() for t in ts)


def test_a_full_disk_stops_the_run_with_one_clear_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bag = tmp_path / "bag"
    g, _ = recorded_graph(bag, {"ticker.period": 0.001})
    real_write, real_writev = os.write, os.writev
    chunks = []

    def full(data: Any) -> None:
        if bytes(data[:1]) == bytes([mcapwriter.OP_CHUNK]):
            chunks.append(len(data))
            if len(chunks) > 3:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def write(fd: int, data: Any) -> int:
        full(data)
        return real_write(fd, data)

    def writev(fd: int, buffers: Any) -> int:
        full(buffers[0])
        return real_writev(fd, buffers)

    monkeypatch.setattr(os, "write", write)  # the writer's system calls: one per chunk
    monkeypatch.setattr(os, "writev", writev)
    g.add(Ticker)
    result = g.run(until=10.0)
    assert result.stop_reason == "the bag writer failed: No space left on device"
    assert result.t_end < 0.25  # the run stopped at the failed chunk (the 4th, t ≈ 0.2 s)
    with pytest.raises(RecorderError, match="cannot write: No space left on device"):
        g.close()


def test_message_indexes_point_at_their_messages(tmp_path: Path) -> None:
    """What ROS 2's MCAP reader does to play a bag in time order: chunk index → message index → record."""
    bag = tmp_path / "bag"
    record_run(bag, {"ticker.period": 0.0001, "ticker.count": 3}, 0.2)
    (mcap_file,) = bag.glob("*.mcap")
    raw = mcap_file.read_bytes()
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and len(summary.chunk_indexes) >= 4  # a chunk at least every 50 ms
    seen = 0
    for ci in summary.chunk_indexes:
        chunk_end = ci.chunk_start_offset + ci.chunk_length
        assert raw[ci.chunk_start_offset] == mcapwriter.OP_CHUNK
        records_start = chunk_end - ci.uncompressed_size  # uncompressed: the records end the chunk record
        at = chunk_end
        for channel_id, index_at in sorted(ci.message_index_offsets.items(), key=lambda kv: kv[1]):
            assert index_at == at  # message indexes follow their chunk, nothing in between
            opcode, length = struct.unpack_from("<BQ", raw, at)
            assert opcode == mcapwriter.OP_MESSAGE_INDEX
            cid, size = struct.unpack_from("<HI", raw, at + 9)
            assert cid == channel_id
            for log_time, offset in struct.iter_unpack("<QQ", raw[at + 15 : at + 15 + size]):
                op, _, ch, _, t_log = struct.unpack_from("<BQHIQ", raw, records_start + offset)
                assert (op, ch, t_log) == (mcapwriter.OP_MESSAGE, channel_id, log_time)
                assert ci.message_start_time <= log_time <= ci.message_end_time
                seen += 1
            at += 9 + length
        assert at == chunk_end + ci.message_index_length
    assert summary.statistics is not None and seen == summary.statistics.message_count == 2 * 3 * 2000


def test_a_recorder_is_a_subscription_of_every_topic_it_records(tmp_path: Path) -> None:
    """A node that builds a message only for its takers (the CAN mirror) sees the recorder as one."""
    g, rec = recorded_graph(tmp_path / "bag")
    with g:
        publisher = g.add(Ticker).pub
        assert publisher.get_subscription_count() == 1  # the recorder alone
        rec.close()  # detached: the topic has no taker left
        assert publisher.get_subscription_count() == 0
