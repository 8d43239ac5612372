"""Rebuild a cut or footerless rosbag2 MCAP bag: what ``mcap recover`` and ``ros2 bag reindex`` do together.

A recording killed outright (SIGKILL, a power cut, a full disk) leaves an MCAP file without its
summary and footer, and no ``metadata.yaml``: ``ros2 bag info``, rosbags and mcap's seeking reader
refuse it. :func:`recover` reads the file from its start as far as its records are whole (every
chunk's CRC checked; a chunk cut short is dropped whole), writes them into a new file with a
summary, the message indexes and a footer (:class:`~eaxle_runtime.mcapwriter.McapWriter`), puts
it in place of the old one, and writes ``metadata.yaml`` with the counts the new file holds.
The run information comes from the file itself: the recorder's ``custom_data`` metadata records
(written when it was set), else a ``rosbag2`` record, else an old ``metadata.yaml``.

A file that is whole already (its summary and footer readable) is kept as it is; only
``metadata.yaml`` is (re)written from it, as ``ros2 bag reindex`` does.
"""

from __future__ import annotations

import dataclasses
import os
import struct
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any, BinaryIO

from mcap.exceptions import EndOfFile
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Chunk, DataEnd, Footer, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from eaxle_runtime import bagmeta
from eaxle_runtime.mcapwriter import McapWriter, message_record

_FLUSH_BYTES = 1 << 20  # loose messages (outside chunks) are written in chunks of this size


class RecoverError(Exception):
    """The bag cannot be recovered; the message names the file and what is wrong."""


@dataclasses.dataclass(frozen=True)
class TopicSummary:
    """One channel of a bag: its topic, type and how many messages its index (or its records) hold."""

    name: str
    typename: str
    count: int


@dataclasses.dataclass(frozen=True)
class Recovery:
    """What :func:`recover` found and wrote (or :func:`inspect` found)."""

    folder: Path | None  # the bag folder written (None for a bare .mcap file)
    file: Path  # the MCAP file
    whole: bool  # the file had its summary and footer: only metadata.yaml was written
    messages: int
    start_ns: int
    end_ns: int
    topics: tuple[TopicSummary, ...]
    custom_data: Mapping[str, str]
    lost: str | None  # what of the input could not be read (a chunk cut short …), None when nothing
    size: int  # bytes of the input file

    def text(self) -> str:
        """A few lines for the terminal."""
        span = f"t = {self.start_ns / 1e9:.3f} … {self.end_ns / 1e9:.3f} s" if self.messages else "no messages"
        state = "whole" if self.whole else "rebuilt"
        lines = [f"{self.file}: {state}, {self.messages} messages, {span}"]
        width = max((len(t.name) for t in self.topics), default=5)
        lines += [f"  {t.name:<{width}}  {t.count:>9}  {t.typename}" for t in self.topics]
        if self.lost:
            lines.append(f"  lost: {self.lost}")
        run = ", ".join(f"{k}={v}" for k, v in self.custom_data.items() if k != "eaxle.parameters" and "\n" not in v)
        lines.append(f"  run information: {run}" if self.custom_data else "  run information: none in the file")
        return "\n".join(lines)


def _mcap_file(path: Path) -> tuple[Path | None, Path]:
    """(bag folder or None, its MCAP file) for a bag folder or a bare ``.mcap`` file."""
    if not path.exists():
        raise RecoverError(f"{path}: no such file or directory")
    if path.is_file():
        if path.suffix != ".mcap":
            raise RecoverError(f"{path}: not a bag (expected a bag folder or a .mcap file)")
        return None, path
    found = sorted(path.glob("*.mcap"))
    if len(found) != 1:
        what = "no .mcap file" if not found else f"{len(found)} .mcap files (one is supported)"
        raise RecoverError(f"{path}: not a one-file MCAP bag folder ({what})")
    return path, found[0]


def _is_whole(file: Path) -> bool:
    """True when the file's footer and summary can be read (a seeking reader opens it)."""
    try:
        with file.open("rb") as f:
            return make_reader(f).get_summary() is not None
    except Exception:  # mcap raises many kinds on a cut file
        return False


class _Records:
    """The records of an MCAP file from its start, chunks opened and checked, as far as they are whole."""

    def __init__(self, stream: BinaryIO, size: int) -> None:
        self.stream = stream
        self.size = size
        self.lost: str | None = None

    def __iter__(self) -> Iterator[Any]:
        at = 0
        reader = StreamReader(self.stream, emit_chunks=True, validate_crcs=True)
        records = reader.records
        while True:
            try:
                rec = next(records)
                if isinstance(rec, Chunk):
                    inner = breakup_chunk(rec, validate_crc=True)
            except StopIteration:
                return
            except Exception as exc:  # a cut or corrupt record: mcap raises many kinds
                if at < self.size:
                    cut = isinstance(exc, (EndOfFile, struct.error))
                    why = "the file ends inside a record" if cut else f"{type(exc).__name__}: {exc}"
                    self.lost = f"bytes {at}–{self.size} ({self.size - at} bytes): {why}"
                return
            if isinstance(rec, (DataEnd, Footer)):
                return
            yield from inner if isinstance(rec, Chunk) else (rec,)
            at = self.stream.tell()


def _type_hash(schema: Schema | None) -> str:
    """The RIHS01 hash of a schema's type, computed from its ros2msg text ("" when it cannot be)."""
    if schema is None or schema.encoding != "ros2msg":
        return ""
    try:
        store = get_typestore(Stores.EMPTY)
        store.register(get_types_from_msg(schema.data.decode(), schema.name))
        return str(store.hash_rihs01(schema.name))
    except Exception:  # a definition rosbags cannot parse: the hash stays unknown
        return ""


def _custom_from_rosbag2(record: Metadata) -> dict[str, str]:
    try:
        doc = bagmeta.load_text(record.metadata.get("serialized_metadata", ""))
    except ValueError:
        return {}
    info = doc.get("rosbag2_bagfile_information", doc)
    custom = info.get("custom_data") if isinstance(info, dict) else None
    return {str(k): str(v) for k, v in custom.items()} if isinstance(custom, dict) else {}


@dataclasses.dataclass
class _Found:
    """What a pass over the records found."""

    header: Header | None = None
    schemas: dict[int, Schema] = dataclasses.field(default_factory=dict)
    channels: dict[int, Channel] = dataclasses.field(default_factory=dict)
    counts: dict[int, int] = dataclasses.field(default_factory=dict)
    custom: dict[str, str] = dataclasses.field(default_factory=dict)
    rosbag2_custom: dict[str, str] = dataclasses.field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int | None = None
    attachments: int = 0

    def message(self, m: Message) -> None:
        self.counts[m.channel_id] = self.counts.get(m.channel_id, 0) + 1
        self.start_ns = m.log_time if self.start_ns is None else min(self.start_ns, m.log_time)
        self.end_ns = m.log_time if self.end_ns is None else max(self.end_ns, m.log_time)


class _Copy:
    """Writes what a pass finds into a new MCAP file, chunk by chunk."""

    def __init__(self, out: McapWriter) -> None:
        self.out = out
        self.groups: dict[int, tuple[list[bytes], list[int]]] = {}
        self.bytes = 0

    def message(self, m: Message) -> None:
        records, times = self.groups.setdefault(m.channel_id, ([], []))
        rec = message_record(m.channel_id, m.log_time, bytes(m.data), m.publish_time, m.sequence)
        records.append(rec)
        times.append(m.log_time)
        self.bytes += len(rec)

    def flush(self) -> None:
        """The messages found since the last chunk as one chunk, each channel's in log-time order."""
        chunk = []
        for cid, (recs, times) in self.groups.items():
            order = sorted(range(len(times)), key=times.__getitem__)  # stable: a file's own order among equals
            chunk.append((cid, [recs[i] for i in order], [times[i] for i in order]))
        self.out.write_chunk(chunk)
        self.groups.clear()
        self.bytes = 0


def _scan(records: _Records, copy: _Copy | None) -> _Found:
    found = _Found()
    for rec in records:
        if isinstance(rec, Message):
            found.message(rec)
            if copy is not None:
                copy.message(rec)
                if copy.bytes >= _FLUSH_BYTES:
                    copy.flush()
        elif isinstance(rec, Header):
            found.header = rec
        elif isinstance(rec, Schema):
            if rec.id not in found.schemas and copy is not None:
                copy.out.add_schema(rec.id, rec.name, rec.encoding, bytes(rec.data))
            found.schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            if rec.id not in found.channels and copy is not None:
                copy.out.add_channel(rec.id, rec.schema_id, rec.topic, rec.message_encoding, rec.metadata)
            found.channels[rec.id] = rec
        elif isinstance(rec, Metadata) and rec.name == bagmeta.CUSTOM_DATA_RECORD:
            found.custom.update(rec.metadata)
            if copy is not None:
                copy.out.add_metadata(rec.name, rec.metadata)
        elif isinstance(rec, Metadata) and rec.name == bagmeta.ROSBAG2_RECORD:
            found.rosbag2_custom = _custom_from_rosbag2(rec)
        elif isinstance(rec, Attachment):
            found.attachments += 1
        if copy is not None and isinstance(rec, Chunk):
            copy.flush()
    if copy is not None:
        copy.flush()
    return found


def _entries(found: _Found) -> list[bagmeta.TopicEntry]:
    out = []
    for cid, ch in sorted(found.channels.items()):
        schema = found.schemas.get(ch.schema_id)
        type_hash = ch.metadata.get("topic_type_hash") or _type_hash(schema)
        profiles = bagmeta.parse_qos_text(ch.metadata.get("offered_qos_profiles", ""))
        out.append(
            bagmeta.TopicEntry(
                ch.topic,
                schema.name if schema else "",
                tuple(profiles),
                type_hash,
                found.counts.get(cid, 0),
                ch.message_encoding,
            )
        )
    return out


def _old_custom(folder: Path | None) -> dict[str, str]:
    """custom_data of an existing metadata.yaml (empty when there is none or it is unreadable)."""
    if folder is None or not (folder / "metadata.yaml").exists():
        return {}
    try:
        custom = bagmeta.read(folder).get("custom_data") or {}
    except (OSError, ValueError, KeyError, TypeError):
        return {}
    return {str(k): str(v) for k, v in custom.items()} if isinstance(custom, dict) else {}


def _result(folder: Path | None, file: Path, whole: bool, found: _Found, custom: Mapping[str, str],
            lost: str | None, size: int) -> Recovery:  # fmt: skip
    topics = tuple(TopicSummary(e.name, e.typename, e.count) for e in _entries(found))
    return Recovery(
        folder=folder,
        file=file,
        whole=whole,
        messages=sum(found.counts.values()),
        start_ns=found.start_ns or 0,
        end_ns=found.end_ns or 0,
        topics=topics,
        custom_data=dict(custom),
        lost=lost,
        size=size,
    )


def _read(file: Path, copy: _Copy | None) -> tuple[_Found, str | None, int]:
    size = file.stat().st_size
    try:
        with file.open("rb") as stream:
            records = _Records(stream, size)
            found = _scan(records, copy)
    except OSError as exc:
        raise RecoverError(f"{file}: cannot read: {exc.strerror or exc}") from exc
    if found.header is None:
        raise RecoverError(f"{file}: not an MCAP file (no MCAP header at its start)")
    lost = records.lost
    if found.attachments:
        note = f"{found.attachments} attachment(s) not carried over"
        lost = f"{lost}; {note}" if lost else note
    return found, lost, size


def _custom(folder: Path | None, found: _Found) -> dict[str, str]:
    """The run information: the custom_data records over the rosbag2 record's over an old metadata.yaml's."""
    return {**_old_custom(folder), **found.rosbag2_custom, **found.custom}


def inspect(path: str | Path) -> Recovery:
    """What the bag at ``path`` (folder or ``.mcap``) holds, read as far as it is whole; nothing is written."""
    folder, file = _mcap_file(Path(path))
    found, lost, size = _read(file, None)
    return _result(folder, file, _is_whole(file), found, _custom(folder, found), lost, size)


def recover(path: str | Path) -> Recovery:
    """Rebuild the bag at ``path`` (a bag folder or a bare ``.mcap`` file) in place; what it now holds.

    The MCAP file is replaced (a new file renamed over it) unless it was whole and sound; a bag
    folder gets a ``metadata.yaml`` whose counts are those of the file.
    """
    folder, file = _mcap_file(Path(path))
    found, lost, size = _read(file, None)
    whole = lost is None and _is_whole(file)
    if not whole:
        found = _rebuild(file, folder)
    custom = _custom(folder, found)
    if folder is not None:
        bagmeta.write(folder, _document(file, found, custom))
    return _result(folder, file, whole, found, custom, lost, size)


def _rebuild(file: Path, folder: Path | None) -> _Found:
    """Copy the whole records of ``file`` into a new file with a summary, then rename it over ``file``."""
    tmp = file.with_name(file.name + ".recovering")
    tmp.unlink(missing_ok=True)
    with file.open("rb") as probe:
        header = _first_header(probe)
    try:
        out = McapWriter(tmp, header.library if header else "", header.profile if header else "ros2")
        try:
            found, _, _ = _read(file, _Copy(out))
            out.add_metadata(
                bagmeta.ROSBAG2_RECORD,
                {"serialized_metadata": bagmeta.serialized(_document(file, found, _custom(folder, found)))},
            )
            out.close()
        except BaseException:
            out.abort()
            raise
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        tmp.replace(file)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return found


def _document(file: Path, found: _Found, custom: Mapping[str, str]) -> dict[str, Any]:
    return bagmeta.document(file.name, _entries(found), found.start_ns or 0, found.end_ns or 0, custom)


def _first_header(stream: BinaryIO) -> Header | None:
    """The file's MCAP header record, or None."""
    try:
        for rec in StreamReader(stream).records:
            return rec if isinstance(rec, Header) else None
    except Exception:  # not an MCAP file: the full read says so
        return None
    return None
