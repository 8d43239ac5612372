"""Read a recorded run: a rosbag2 bag folder or a bare ``.mcap`` file, into numpy columns.

What ``eaxle run --record DIR`` and ``ros2 bag record -s mcap`` write (README.md, "Recording and
crashes"): ``metadata.yaml`` (version 9) beside one MCAP file, CDR payloads, ros2msg schemas.
Messages are decoded with the definitions the bag itself carries, so a bag stays readable when the
``.msg`` files move on, and only the fields asked for are decoded (:mod:`eaxle_analysis.cdrcolumns`).

The run information (``custom_data``) comes from ``metadata.yaml``, or, for a bare MCAP file or a
cut one, from the file itself: the ``custom_data`` metadata records the recorder writes the moment
the information is set, over the ``rosbag2`` record rosbag2 and rosbags write at close.

A file cut short (a killed recorder, a copy that stopped, a corrupted tail) is read as far as its
records are whole: the MCAP records are streamed from the start until the first broken one, and
:attr:`Bag.truncated` says where and why it ended.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from numpy.typing import NDArray
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from eaxle_analysis.cdrcolumns import ColumnDecoder, field_paths
from eaxle_runtime.bagrecover import TopicSummary

NS = 1_000_000_000
#: the MCAP metadata records with the run information: the recorder's (one per key), rosbag2's (at close)
CUSTOM_DATA_RECORD = "custom_data"
ROSBAG2_RECORD = "rosbag2"
STAMP_SEC = "header.stamp.sec"
STAMP_NANOSEC = "header.stamp.nanosec"

#: progress(messages read so far, messages expected, 0 when unknown)
Progress = Callable[[int, int], None]
_PROGRESS_EVERY = 16384


class BagError(Exception):
    """A bag cannot be read at all; the message names the file and what is wrong."""


@dataclasses.dataclass(frozen=True)
class Table:
    """The decoded fields of one topic, in time order."""

    topic: str
    typename: str
    t_ns: NDArray[np.int64]
    columns: Mapping[str, NDArray[Any]]

    @property
    def t(self) -> NDArray[np.float64]:
        """Time of each message in seconds (simulated time of the run)."""
        return self.t_ns.astype(np.float64) / NS

    def __getitem__(self, name: str) -> NDArray[Any]:
        return self.columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def __len__(self) -> int:
        return int(self.t_ns.size)


@dataclasses.dataclass(frozen=True)
class Bag:
    """What was read from one bag."""

    path: Path
    custom_data: Mapping[str, str]
    topics: Mapping[str, TopicSummary]
    tables: Mapping[str, Table]
    constants: Mapping[str, Mapping[str, Any]]  # per message type, its constants (MODE_1 = 1, …)
    missing_fields: Mapping[str, tuple[str, ...]]  # per topic, requested fields its type lacks
    truncated: str | None  # why the bag's data are incomplete (cut short, corrupt); None for a sound bag
    messages_read: int
    read_seconds: float
    notes: tuple[str, ...] = ()

    @property
    def end_s(self) -> float:
        """Time of the last message read, s."""
        ends = [int(tab.t_ns[-1]) for tab in self.tables.values() if len(tab)]
        return max(ends) / NS if ends else 0.0


@dataclasses.dataclass
class _Raw:
    """Payloads of one topic as read, before decoding."""

    typename: str
    log_ns: list[int] = dataclasses.field(default_factory=list)
    data: list[bytes] = dataclasses.field(default_factory=list)


def _storage_files(path: Path) -> tuple[list[Path], dict[str, Any] | None, list[str]]:
    """The MCAP files of ``path`` and its parsed metadata.yaml (None for a bare file)."""
    notes: list[str] = []
    if not path.exists():
        raise BagError(f"{path}: no such file or directory")
    if path.is_file():
        if path.suffix != ".mcap":
            raise BagError(f"{path}: not a bag (expected a bag folder with metadata.yaml or a .mcap file)")
        return [path], None, notes
    meta_path = path / "metadata.yaml"
    if not meta_path.exists():
        found = sorted(path.glob("*.mcap"))
        if not found:
            raise BagError(f"{path}: not a bag folder (no metadata.yaml and no .mcap file)")
        notes.append(f"{path}: no metadata.yaml; read {', '.join(f.name for f in found)} directly")
        return found, None, notes
    try:
        doc = yaml.safe_load(meta_path.read_text(encoding="utf-8"))
        info = doc["rosbag2_bagfile_information"]
        files = [path / Path(p).name for p in info["relative_file_paths"]]
        storage = info.get("storage_identifier", "")
    except (OSError, ValueError, yaml.YAMLError, KeyError, TypeError) as exc:  # ValueError: not UTF-8
        raise BagError(f"{meta_path}: not a rosbag2 metadata file ({type(exc).__name__}: {exc})") from exc
    if storage != "mcap":
        raise BagError(f"{meta_path}: storage {storage!r} is not supported (record with -s mcap)")
    missing = [f.name for f in files if not f.exists()]
    if missing:
        raise BagError(f"{path}: metadata.yaml lists {', '.join(missing)}, which is missing")
    return files, info, notes


def _custom_from_mcap(files: Sequence[Path]) -> dict[str, str]:
    """custom_data from the metadata records inside MCAP files (empty when absent)."""
    closing: dict[str, str] = {}
    recorded: dict[str, str] = {}
    for f in files:
        try:
            with f.open("rb") as stream:
                for record in make_reader(stream).iter_metadata():
                    _take_custom(record, closing, recorded)
        except (McapError, OSError, ValueError):
            continue
    return {**closing, **recorded}


def _take_custom(record: Metadata, closing: dict[str, str], recorded: dict[str, str]) -> None:
    """Collect a metadata record's run information: the recorder's ones, and rosbag2's at close."""
    if record.name == CUSTOM_DATA_RECORD:
        recorded.update(record.metadata)
    elif record.name == ROSBAG2_RECORD:
        closing.update(_custom_from_record(record.metadata))


def _custom_from_record(metadata: Mapping[str, str]) -> dict[str, str]:
    """custom_data of a ``rosbag2`` MCAP metadata record's serialized bag information."""
    try:
        doc = yaml.safe_load(metadata.get("serialized_metadata", "")) or {}
        info = doc.get("rosbag2_bagfile_information", doc) or {}  # rosbags writes the inner map
        custom = info.get("custom_data") or {}
        return {str(k): str(v) for k, v in custom.items()}
    except (yaml.YAMLError, AttributeError):
        return {}


def _typestore(definitions: Iterable[tuple[str, str]]) -> Typestore:
    """A typestore of the (type name, ros2msg text with dependencies) pairs a bag carries."""
    store = get_typestore(Stores.EMPTY)
    for typename, text in definitions:
        if text and typename not in store.fielddefs:
            store.register(get_types_from_msg(text, typename))
    return store


def _read_indexed(
    bag_path: Path, wanted: Iterable[str], progress: Progress | None
) -> tuple[dict[str, _Raw], dict[str, TopicSummary], Typestore]:
    """Every message of the wanted topics through rosbags' indexed reader."""
    raws: dict[str, _Raw] = {}
    with Reader(bag_path) as reader:
        topics = {c.topic: TopicSummary(c.topic, c.msgtype, c.msgcount) for c in reader.connections}
        store = _typestore((c.msgtype, c.msgdef.data) for c in reader.connections)
        conns = [c for c in reader.connections if c.topic in set(wanted)]
        total = sum(c.msgcount for c in conns)
        for c in conns:
            raws.setdefault(c.topic, _Raw(c.msgtype))
        messages = reader.messages(connections=conns) if conns else ()  # rosbags reads every topic for []
        for n, (conn, t_ns, data) in enumerate(messages, start=1):
            raw = raws[conn.topic]
            raw.log_ns.append(t_ns)
            raw.data.append(data)
            if progress is not None and n % _PROGRESS_EVERY == 0:
                progress(n, total)
    return raws, topics, store


def _stream_records(files: Sequence[Path]) -> Iterator[Any]:
    for f in files:
        with f.open("rb") as stream:
            yield from StreamReader(stream, skip_magic=False, emit_chunks=False, validate_crcs=True).records


def _read_stream(
    files: Sequence[Path], wanted: Iterable[str], progress: Progress | None
) -> tuple[dict[str, _Raw], dict[str, TopicSummary], Typestore, str | None, dict[str, str]]:
    """Stream the MCAP records from the start, as far as they are whole (a truncated or corrupt file)."""
    wanted_set = set(wanted)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    counts: dict[int, int] = {}
    raws: dict[str, _Raw] = {}
    closing: dict[str, str] = {}
    recorded: dict[str, str] = {}
    problem: str | None = None
    n = 0
    last_ns = 0
    try:
        for record in _stream_records(files):
            if isinstance(record, Message):
                counts[record.channel_id] = counts.get(record.channel_id, 0) + 1
                ch = channels.get(record.channel_id)
                last_ns = max(last_ns, record.log_time)
                if ch is not None and ch.topic in wanted_set:
                    raw = raws.setdefault(ch.topic, _Raw(schemas[ch.schema_id].name))
                    raw.log_ns.append(record.log_time)
                    raw.data.append(bytes(record.data))
                    n += 1
                    if progress is not None and n % _PROGRESS_EVERY == 0:
                        progress(n, 0)
            elif isinstance(record, Schema):
                schemas[record.id] = record
            elif isinstance(record, Channel):
                channels[record.id] = record
            elif isinstance(record, Metadata):
                _take_custom(record, closing, recorded)
    except Exception as exc:  # any broken record ends the readable part: mcap raises many kinds
        problem = (
            f"the data end early ({type(exc).__name__}: {exc or 'end of file inside a record'}); "
            f"{sum(counts.values())} messages up to t = {last_ns / NS:.3f} s are readable"
        )
    if not channels:
        raise BagError(f"{files[0]}: no readable MCAP channel records ({problem or 'empty file'})")
    topics: dict[str, TopicSummary] = {}
    for cid, ch in channels.items():
        typename = schemas[ch.schema_id].name if ch.schema_id in schemas else ""
        prev = topics.get(ch.topic)
        topics[ch.topic] = TopicSummary(ch.topic, typename, counts.get(cid, 0) + (prev.count if prev else 0))
    store = _typestore((s.name, s.data.decode("utf-8", errors="replace")) for s in schemas.values())
    return raws, topics, store, problem, {**closing, **recorded}


def _decode(topic: str, raw: _Raw, fields: Sequence[str], store: Typestore) -> tuple[Table, tuple[str, ...]]:
    """Decode the wanted fields (plus the header stamp) of one topic, sorted by time."""
    if raw.typename not in store.fielddefs:
        raise BagError(f"no message definition for {raw.typename} (topic {topic}) in the bag")
    paths = field_paths(store, raw.typename)
    known = [f for f in fields if f in paths]
    missing = tuple(f for f in fields if f not in paths)
    stamped = STAMP_SEC in paths and STAMP_NANOSEC in paths
    extra = [STAMP_SEC, STAMP_NANOSEC] if stamped else []
    cols = ColumnDecoder(store, raw.typename, [*dict.fromkeys([*known, *extra])]).decode(raw.data)
    log_ns = np.asarray(raw.log_ns, dtype=np.int64)
    t_ns = log_ns
    if stamped:
        header_ns = cols[STAMP_SEC].astype(np.int64) * NS + cols[STAMP_NANOSEC].astype(np.int64)
        if header_ns.size and np.any(header_ns != 0):
            t_ns = header_ns  # the publisher's simulated time, also in bags recorded on a wall clock
        for f in extra:
            if f not in known:
                del cols[f]
    order = np.argsort(t_ns, kind="stable")
    if np.any(order != np.arange(order.size)):
        t_ns = t_ns[order]
        cols = {k: v[order] for k, v in cols.items()}
    return Table(topic, raw.typename, t_ns, cols), missing


def read_bag(path: str | Path, wanted: Mapping[str, Sequence[str]], progress: Progress | None = None) -> Bag:
    """Read the ``wanted`` fields (topic → dotted field paths) of the bag at ``path``.

    Topics the bag lacks are simply absent from :attr:`Bag.tables` (the caller says what that
    costs); fields a topic's type lacks are listed in :attr:`Bag.missing_fields`. Raises
    :class:`BagError` when nothing can be read.
    """
    path = Path(path)
    t_start = time.perf_counter()
    files, meta, notes = _storage_files(path)
    custom = {str(k): str(v) for k, v in ((meta or {}).get("custom_data") or {}).items()}
    truncated: str | None = None
    try:
        raws, topics, store = _read_indexed(path if meta is not None else files[0], wanted, progress)
        if meta is None:
            custom = _custom_from_mcap(files)
    except Exception as exc:  # a broken index or record: rosbags raises many kinds; read what is whole
        raws, topics, store, problem, streamed_custom = _read_stream(files, wanted, progress)
        truncated = problem or f"the index cannot be read ({exc}); the records were read in sequence"
        if meta is None:
            custom = streamed_custom
    if meta is None and not custom:
        notes.append(f"{path}: the bag carries no custom_data (run information)")
    tables: dict[str, Table] = {}
    missing: dict[str, tuple[str, ...]] = {}
    constants: dict[str, dict[str, Any]] = {
        t: {name: value for name, _, value in store.fielddefs[t][0]} for t in store.fielddefs
    }
    damage = [truncated] if truncated else []
    n = 0
    for topic, raw in raws.items():
        try:
            tables[topic], lost = _decode(topic, raw, wanted[topic], store)
        except (BagError, ValueError) as exc:
            damage.append(f"topic {topic} cannot be decoded ({exc})")
            continue
        if lost:
            missing[topic] = lost
        n += len(raw.data)
    truncated = "; ".join(damage) or None
    if progress is not None:
        progress(n, n)
    if truncated is not None and not n:
        raise BagError(f"{path}: {truncated}; no message of the wanted topics could be read")
    return Bag(
        path=path,
        custom_data=custom,
        topics=topics,
        tables=tables,
        constants=constants,
        missing_fields=missing,
        truncated=truncated,
        messages_read=n,
        read_seconds=time.perf_counter() - t_start,
        notes=tuple(notes),
    )
