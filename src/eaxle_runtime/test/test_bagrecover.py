"""Recovering cut bags: killed recordings, files cut anywhere, corrupt chunks; read back independently."""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.data_stream import ReadDataStream
from mcap.reader import make_reader
from mcap.records import Chunk, Message
from mcap.stream_reader import StreamReader, breakup_chunk
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from eaxle_runtime import bagmeta
from eaxle_runtime.backend import EMBEDDED
from eaxle_runtime.bagrecover import RecoverError, inspect, recover
from eaxle_runtime.graph import Graph
from eaxle_runtime.messages import Clock
from eaxle_runtime.recorder import Recorder

from .test_recorder import killed_recording, record_run

NS = 1_000_000_000


def killed_bag(tmp_path: Path, kill_at: float) -> Path:
    """A recording whose process group was SIGKILLed at simulated time ``kill_at``."""
    bag = tmp_path / f"killed_{kill_at:g}"
    killed_recording(bag, kill_at)
    return bag


def whole_bag(path: Path) -> Path:
    record_run(path, {"ticker.period": 0.0002}, 0.5, custom={"test.run": "whole"})
    return path


def read_independently(bag: Path) -> dict[str, list[int]]:
    """Stamps per topic through mcap's seeking reader (CRCs checked) and its ROS 2 decoder."""
    (mcap_file,) = bag.glob("*.mcap") if bag.is_dir() else (bag,)
    stamps: dict[str, list[int]] = {}
    with mcap_file.open("rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        for _, channel, message, decoded in reader.iter_decoded_messages():
            assert int(decoded.clock.sec) * NS + int(decoded.clock.nanosec) == message.log_time
            stamps.setdefault(channel.topic, []).append(message.log_time)
        assert summary.statistics.message_count == sum(map(len, stamps.values()))
    return stamps


def rosbags_counts(bag: Path) -> dict[str, int]:
    with Reader(bag) as reader:
        counted: dict[str, int] = {}
        for conn, _, _ in reader.messages():
            counted[conn.topic] = counted.get(conn.topic, 0) + 1
        assert counted == {c.topic: c.msgcount for c in reader.connections if c.msgcount}
        return {c.topic: c.msgcount for c in reader.connections}


def metadata_counts(bag: Path) -> dict[str, int]:
    info = bagmeta.read(bag)
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert info["message_count"] == sum(counts.values())
    return counts


@pytest.mark.parametrize("kill_at", [0.3, 1.2345])
def test_a_killed_recording_is_rebuilt_and_every_reader_opens_it(tmp_path: Path, kill_at: float) -> None:
    bag = killed_bag(tmp_path, kill_at)
    with pytest.raises(FileNotFoundError, match="metadata"):  # rosbags: no metadata.yaml, no bag
        Reader(bag).open()
    before = inspect(bag)
    assert not before.whole and before.custom_data == {"test.run": "killed-bag"}
    result = recover(bag)
    assert not result.whole and result.lost is None  # killed between chunks: nothing torn
    assert result.custom_data == {"test.run": "killed-bag"}
    assert result.messages == before.messages
    stamps = read_independently(bag)
    assert kill_at * NS - max(stamps["/a"]) <= Recorder.FLUSH_NS + 1_000_000
    assert stamps["/a"] == list(range(1_000_000, max(stamps["/a"]) + 1, 1_000_000))
    counts = {topic: len(ts) for topic, ts in stamps.items()}
    assert rosbags_counts(bag) == metadata_counts(bag) == counts
    info = bagmeta.read(bag)
    assert info["custom_data"] == {"test.run": "killed-bag"}
    topic = next(t["topic_metadata"] for t in info["topics_with_message_count"] if t["topic_metadata"]["name"] == "/a")
    assert topic["type"] == Clock.__msgtype__ and topic["type_description_hash"].startswith("RIHS01_")
    assert topic["offered_qos_profiles"][0]["reliability"] == "reliable"
    again = recover(bag)  # idempotent: now whole, only metadata.yaml is rewritten
    assert again.whole and again.messages == result.messages


def test_a_recording_killed_before_its_first_message(tmp_path: Path) -> None:
    bag = killed_bag(tmp_path, 0.0005)
    result = recover(bag)
    assert result.messages == 0 and result.custom_data == {"test.run": "killed-bag"}
    assert read_independently(bag) == {}
    assert rosbags_counts(bag) == metadata_counts(bag) == {"/a": 0, "/b": 0}


def cut_point(summary: Any, raw: bytes, where: str) -> tuple[int, bool]:
    """A byte offset to cut the bag ``raw`` at, and whether the cut tears a record of its data section."""
    chunks = summary.chunk_indexes
    if where == "inside the third chunk":
        return chunks[2].chunk_start_offset + chunks[2].chunk_length // 2, True
    if where == "inside the last chunk's message indexes":
        last = chunks[-1]
        return last.chunk_start_offset + last.chunk_length + last.message_index_length - 7, True
    if where == "between two chunks":
        return chunks[4].chunk_start_offset, False
    assert where == "in the summary"
    (summary_start,) = struct.unpack_from("<Q", raw, len(raw) - 37 + 9)  # the footer's first field
    return summary_start + 40, False


@pytest.mark.parametrize(
    "where",
    ["inside the third chunk", "inside the last chunk's message indexes", "between two chunks", "in the summary"],
)
def test_a_file_cut_anywhere_keeps_its_whole_chunks(tmp_path: Path, where: str) -> None:
    bag = whole_bag(tmp_path / "bag")
    full = read_independently(bag)
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    raw = mcap_file.read_bytes()
    at, torn = cut_point(summary, raw, where)
    mcap_file.write_bytes(raw[:at])
    (bag / "metadata.yaml").unlink()
    result = recover(bag)
    assert (result.lost is not None) == torn  # a torn record is named, a clean cut loses nothing
    assert not torn or (result.lost is not None and "the file ends inside a record" in result.lost)
    stamps = read_independently(bag)
    for topic, ts in stamps.items():
        assert ts == full[topic][: len(ts)]  # a prefix of what was recorded, in order
    assert sum(map(len, stamps.values())) == result.messages > 0
    assert rosbags_counts(bag) == metadata_counts(bag) == {t: len(stamps.get(t, [])) for t in full}
    assert result.custom_data == {"test.run": "whole"}
    if where == "in the summary":
        assert stamps == full


def messages_in_chunk(mcap_file: Path, ci: Any) -> int:
    with mcap_file.open("rb") as f:
        f.seek(ci.chunk_start_offset + 9)  # past the chunk record's opcode and length
        chunk = Chunk.read(ReadDataStream(f))
    return sum(isinstance(r, Message) for r in breakup_chunk(chunk))


def test_a_corrupt_chunk_ends_what_is_kept(tmp_path: Path) -> None:
    bag = whole_bag(tmp_path / "bag")
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    first, second, third = summary.chunk_indexes[:3]
    kept = messages_in_chunk(mcap_file, first) + messages_in_chunk(mcap_file, second)
    raw = bytearray(mcap_file.read_bytes())
    raw[third.chunk_start_offset + third.chunk_length - 100] ^= 0xFF  # a flipped byte in its records
    mcap_file.write_bytes(bytes(raw))
    result = recover(bag)
    assert result.lost is not None and "crc" in result.lost.lower()
    assert result.messages == kept
    assert result.end_ns == max(first.message_end_time, second.message_end_time)
    assert rosbags_counts(bag) == metadata_counts(bag)


def test_a_whole_bag_keeps_its_file_and_gets_its_metadata_back(tmp_path: Path) -> None:
    bag = whole_bag(tmp_path / "bag")
    (mcap_file,) = bag.glob("*.mcap")
    raw = mcap_file.read_bytes()
    original = yaml.safe_load((bag / "metadata.yaml").read_text())
    (bag / "metadata.yaml").unlink()
    result = recover(bag)
    assert result.whole and result.lost is None
    assert mcap_file.read_bytes() == raw
    assert yaml.safe_load((bag / "metadata.yaml").read_text()) == original


def other_writer_bag(bag: Path, times: list[int]) -> Path:
    """A bag by rosbags' writer: one /a channel of Clock messages logged (and stamped) at ``times``."""
    store = Graph().types.store
    writer = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    conn = writer.add_connection("/a", Clock.__msgtype__, typestore=store)
    for t in times:
        writer.write(conn, t, store.serialize_cdr(Clock(clock=EMBEDDED.time(t)), Clock.__msgtype__))
    writer.close()
    return bag


def test_a_footerless_bag_of_another_writer(tmp_path: Path) -> None:
    """rosbags' writer (schemas and channels inside its chunks, no topic_type_hash): hashes from the schemas."""
    bag = other_writer_bag(tmp_path / "other", [k * 1_000_000 for k in range(1, 2001)])
    original = bagmeta.read(bag)
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    first = summary.chunk_indexes[0]
    raw = mcap_file.read_bytes()
    mcap_file.write_bytes(raw[: first.chunk_start_offset + first.chunk_length + first.message_index_length])
    (bag / "metadata.yaml").unlink()
    result = recover(bag)
    assert result.messages == summary.chunk_indexes[0].message_end_time // 1_000_000
    info = bagmeta.read(bag)
    (topic,) = info["topics_with_message_count"]
    assert (
        topic["topic_metadata"]["type_description_hash"]
        == original["topics_with_message_count"][0]["topic_metadata"]["type_description_hash"]
    )
    assert rosbags_counts(bag) == metadata_counts(bag) == {"/a": result.messages}


def test_log_times_out_of_order_are_recovered_in_order_within_their_chunk_bounds(tmp_path: Path) -> None:
    """Another writer's channel whose log times go back and forth: each recovered chunk is ordered and bounds them."""
    times = [(k * 7919) % 3001 * 1_000_000 + 1_000_000 for k in range(3001)]  # a permutation of 1 … 3001 ms
    bag = other_writer_bag(tmp_path / "shuffled", times)
    (mcap_file,) = bag.glob("*.mcap")
    with mcap_file.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    first = summary.chunk_indexes[0]  # the file cut after its first chunk: rebuilt, not kept
    mcap_file.write_bytes(mcap_file.read_bytes()[: first.chunk_start_offset + first.chunk_length])
    (bag / "metadata.yaml").unlink()
    result = recover(bag)
    kept = [t for t in times if first.message_start_time <= t <= first.message_end_time]
    assert 0 < result.messages <= len(kept)
    with mcap_file.open("rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None
        for index in summary.chunk_indexes:
            f.seek(index.chunk_start_offset)
            chunk = next(r for r in StreamReader(f, skip_magic=True, emit_chunks=True).records if isinstance(r, Chunk))
            logged = [r.log_time for r in breakup_chunk(chunk) if isinstance(r, Message)]
            assert logged == sorted(logged)
            assert (index.message_start_time, index.message_end_time) == (logged[0], logged[-1])
        recovered = sorted(m.log_time for _, _, m in reader.iter_messages())
        assert len(recovered) == result.messages and set(recovered) <= set(kept)


def test_a_bare_mcap_file_is_rebuilt_in_place(tmp_path: Path) -> None:
    bag = killed_bag(tmp_path, 0.4)
    (mcap_file,) = bag.glob("*.mcap")
    bare = tmp_path / "bare.mcap"
    mcap_file.rename(bare)
    result = recover(bare)
    assert result.folder is None and result.messages > 0
    assert sum(map(len, read_independently(bare).values())) == result.messages


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda p: p.write_bytes(b"not an mcap file at all" * 10), "not an MCAP file"),
        (lambda p: p.write_bytes(b""), "not an MCAP file"),
    ],
)
def test_what_is_not_a_bag_is_one_clear_error(tmp_path: Path, make: Any, message: str) -> None:
    path = tmp_path / "x.mcap"
    make(path)
    with pytest.raises(RecoverError, match=message):
        recover(path)
    folder = tmp_path / "folder"
    folder.mkdir()
    with pytest.raises(RecoverError, match=r"no \.mcap file"):
        recover(folder)
    with pytest.raises(RecoverError, match="no such file"):
        inspect(tmp_path / "missing")
