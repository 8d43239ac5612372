"""An append-only MCAP writer whose file is readable however the writing process ends.

It writes the records of the MCAP specification (https://mcap.dev/spec) as rosbag2's MCAP storage
plugin does, uncompressed: the header (profile ``ros2``), then schemas, channels and metadata
records as soon as they are added, then chunks of message records (grouped by channel), each
followed by its message indexes; at :meth:`McapWriter.close` the data end, the summary (schemas,
channels, chunk indexes, metadata indexes, statistics, summary offsets) and the footer.

Every record goes to the file with one system call (``os.write``, or ``os.writev`` of a chunk's
parts: its head, each channel's records, its message indexes) when it is complete, so the
operating system holds it even if the process is killed the next instant (SIGKILL, the OOM
killer): a killed writer loses only the messages it had not yet handed over in a chunk.
:mod:`eaxle_runtime.bagrecover` rebuilds the summary of such a file. With ``sync`` a background
thread asks the disk to store what was written (``fdatasync``) at most every :data:`SYNC_PERIOD`
of wall time (as soon as its previous request finished, if that was longer ago), so a power cut
loses at most what was written in the last ≈ 0.1 s and the request that was running (one request
per chunk is some 400 a second at 20× real time, and the file system's work for them slowed the
graph's thread by a third). Chunks carry the CRC-32 of their records, so a reader can tell a torn
chunk from a whole one.
"""

from __future__ import annotations

import itertools
import os
import struct
import threading
import zlib
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

MAGIC = b"\x89MCAP0\r\n"
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_STATISTICS, OP_METADATA = 0x07, 0x08, 0x0B, 0x0C
OP_METADATA_INDEX, OP_SUMMARY_OFFSET, OP_DATA_END = 0x0D, 0x0E, 0x0F

#: a message record up to its times: opcode, record length, channel id, sequence
_MESSAGE_PREFIX = struct.Struct("<BQHI")
_TIMES = struct.Struct("<QQ")
_RECORD = struct.Struct("<BQ")
_U16, _U32, _U64 = struct.Struct("<H"), struct.Struct("<I"), struct.Struct("<Q")
#: the most buffers one ``os.writev`` takes (POSIX IOV_MAX; Linux: 1024)
_IOV_MAX = 1024


def record(opcode: int, body: bytes) -> bytes:
    """One MCAP record: opcode, length, body."""
    return _RECORD.pack(opcode, len(body)) + body


def string(text: str) -> bytes:
    """An MCAP string: uint32 byte length and UTF-8 bytes."""
    raw = text.encode()
    return _U32.pack(len(raw)) + raw


def string_map(values: Mapping[str, str]) -> bytes:
    """An MCAP map<string, string> (entries sorted by key, as the spec's writers do)."""
    body = b"".join(string(k) + string(v) for k, v in sorted(values.items()))
    return _U32.pack(len(body)) + body


def message_prefix(channel: int, data_size: int, sequence: int = 0) -> bytes:
    """A message record up to its two times (log and publish time, then the data, follow)."""
    return _MESSAGE_PREFIX.pack(OP_MESSAGE, 22 + data_size, channel, sequence)


def message_record(
    channel: int, log_time: int, data: bytes, publish_time: int | None = None, sequence: int = 0
) -> bytes:
    """A whole message record (what the recorder's compiled serializers produce in one go)."""
    t_pub = log_time if publish_time is None else publish_time
    return message_prefix(channel, len(data), sequence) + _TIMES.pack(log_time, t_pub) + data


#: s of wall time: the least time between two ``fdatasync`` requests of a writer.
SYNC_PERIOD = 0.1


class _Syncer:
    """A thread that calls ``fdatasync`` when data were written since its last call, at most every SYNC_PERIOD."""

    def __init__(self, fd: int) -> None:
        self.fd = fd
        self.wanted = threading.Event()
        self.closing = threading.Event()
        self.thread = threading.Thread(target=self._loop, name="mcap-fdatasync", daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while True:
            self.wanted.wait()
            self.wanted.clear()
            if self.closing.is_set():
                return
            try:
                os.fdatasync(self.fd)
            except OSError:
                return  # a file system without sync: nothing more to do
            if self.closing.wait(SYNC_PERIOD):
                return

    def close(self) -> None:
        self.closing.set()
        self.wanted.set()
        self.thread.join()


class McapWriter:
    """Write one MCAP file at ``path`` (created; an existing file is an error)."""

    def __init__(self, path: str | Path, library: str, profile: str = "ros2", sync: bool = False) -> None:
        self.path = Path(path)
        self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        self._offset = 0
        self._schemas: list[bytes] = []  # the records, repeated in the summary
        self._channels: list[bytes] = []
        self._chunk_indexes: list[bytes] = []
        self._metadata_indexes: list[bytes] = []
        self.counts: dict[int, int] = {}  # messages written per channel id
        self.start_time: int | None = None
        self.end_time: int | None = None
        self._closed = False
        self._syncer = _Syncer(self._fd) if sync else None
        try:
            self._write(MAGIC + record(OP_HEADER, string(profile) + string(library)))
        except OSError:  # a full or failing disk: leave no descriptor or thread behind
            if self._syncer is not None:
                self._syncer.close()
            os.close(self._fd)
            raise

    def _write(self, *parts: bytes) -> int:
        """Append ``parts`` one after the other, in one system call; the file offset where they start."""
        at = self._offset
        size = sum(map(len, parts))
        if len(parts) == 1 or len(parts) > _IOV_MAX:
            done, rest = 0, memoryview(b"".join(parts))
        else:
            done = os.writev(self._fd, parts)  # no copy of a chunk's parts into one buffer
            rest = memoryview(b"".join(parts))[done:] if done < size else memoryview(b"")
        while rest:  # what the call did not take (a full disk: the next call fails)
            n = os.write(self._fd, rest)
            rest = rest[n:]
        self._offset += size
        if self._syncer is not None:
            self._syncer.wanted.set()
        return at

    # ---- data section ----------------------------------------------------------------------------
    def add_schema(self, schema_id: int, name: str, encoding: str, data: bytes) -> None:
        """A schema record (ids start at 1; 0 means 'no schema')."""
        rec = record(OP_SCHEMA, _U16.pack(schema_id) + string(name) + string(encoding) + _U32.pack(len(data)) + data)
        self._schemas.append(rec)
        self._write(rec)

    def add_channel(
        self, channel_id: int, schema_id: int, topic: str, encoding: str, metadata: Mapping[str, str]
    ) -> None:
        """A channel record."""
        body = _U16.pack(channel_id) + _U16.pack(schema_id) + string(topic) + string(encoding) + string_map(metadata)
        rec = record(OP_CHANNEL, body)
        self._channels.append(rec)
        self.counts.setdefault(channel_id, 0)
        self._write(rec)

    def add_metadata(self, name: str, values: Mapping[str, str]) -> None:
        """A metadata record, written at once (a cut file still carries it)."""
        rec = record(OP_METADATA, string(name) + string_map(values))
        at = self._write(rec)
        self._metadata_indexes.append(record(OP_METADATA_INDEX, _U64.pack(at) + _U64.pack(len(rec)) + string(name)))

    def write_chunk(self, channels: Sequence[tuple[int, Sequence[bytes], Sequence[int]]]) -> None:
        """One chunk, then its message indexes: per channel id, its whole message records and their log times.

        The records of a channel are laid out together, in the order given (readers order
        messages by log time through the indexes, as the MCAP specification lets writers group them);
        a channel's log times must not decrease (its first and last are the chunk's bounds).
        """
        groups = [(cid, records, times) for cid, records, times in channels if records]
        if not groups:
            return
        blobs = [b"".join(records) for _, records, _ in groups]
        size = sum(map(len, blobs))
        t_first = min([times[0] for _, _, times in groups])
        t_last = max([times[-1] for _, _, times in groups])
        crc = 0
        for blob in blobs:
            crc = zlib.crc32(blob, crc)
        head = _U64.pack(t_first) + _U64.pack(t_last) + _U64.pack(size) + _U32.pack(crc) + string("") + _U64.pack(size)
        chunk = _RECORD.pack(OP_CHUNK, len(head) + size) + head
        indexes: list[bytes] = []
        positions: list[tuple[int, int]] = []  # (channel id, offset of its index from the chunk's start)
        at = len(chunk) + size
        base = 0
        for (cid, records, times), blob in zip(groups, blobs, strict=True):
            n = len(records)
            first = len(records[0])
            if len(blob) == n * first:  # one layout, the usual case: offsets in steps of the record size
                offsets: Iterable[int] = range(base, base + len(blob), first)
            else:
                offsets = itertools.accumulate(map(len, records[:-1]), initial=base)
            pairs: list[int] = [0] * (2 * n)  # (log time, offset) per message, interleaved without a loop
            pairs[::2] = times
            pairs[1::2] = offsets
            rec = struct.pack(f"<BQHI{2 * n}Q", OP_MESSAGE_INDEX, 2 + 4 + 16 * n, cid, 16 * n, *pairs)  # one record
            positions.append((cid, at))
            indexes.append(rec)
            at += len(rec)
            base += len(blob)
            self.counts[cid] = self.counts.get(cid, 0) + n
        index_bytes = b"".join(indexes)
        start = self._write(chunk, *blobs, index_bytes)
        offsets_map = b"".join(_U16.pack(cid) + _U64.pack(start + rel) for cid, rel in positions)
        self._chunk_indexes.append(
            record(
                OP_CHUNK_INDEX,
                _U64.pack(t_first) + _U64.pack(t_last) + _U64.pack(start) + _U64.pack(len(chunk) + size)
                + _U32.pack(len(offsets_map)) + offsets_map + _U64.pack(len(index_bytes)) + string("")
                + _U64.pack(size) + _U64.pack(size),
            )
        )  # fmt: skip
        self.start_time = t_first if self.start_time is None else min(self.start_time, t_first)
        self.end_time = t_last if self.end_time is None else max(self.end_time, t_last)

    # ---- summary ---------------------------------------------------------------------------------
    def close(self) -> None:
        """The data end, the summary and the footer; then close the file. Idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            self._write(record(OP_DATA_END, _U32.pack(0)))
            summary_start = self._offset
            groups: list[tuple[int, int, int]] = []
            parts: list[bytes] = []
            pos = summary_start
            stats = self._statistics()
            for opcode, recs in (
                (OP_SCHEMA, self._schemas),
                (OP_CHANNEL, self._channels),
                (OP_CHUNK_INDEX, self._chunk_indexes),
                (OP_METADATA_INDEX, self._metadata_indexes),
                (OP_STATISTICS, [stats]),
            ):
                if recs:
                    size = sum(map(len, recs))
                    groups.append((opcode, pos, size))
                    parts.extend(recs)
                    pos += size
            offsets = [record(OP_SUMMARY_OFFSET, bytes([op]) + _U64.pack(at) + _U64.pack(n)) for op, at, n in groups]
            footer = record(OP_FOOTER, _U64.pack(summary_start) + _U64.pack(pos) + _U32.pack(0))
            self._write(b"".join((*parts, *offsets, footer, MAGIC)))
        finally:
            if self._syncer is not None:
                self._syncer.close()
                os.fsync(self._fd)
            os.close(self._fd)

    def abort(self) -> None:
        """Close the file as it is (no summary): what a killed writer leaves."""
        if not self._closed:
            self._closed = True
            if self._syncer is not None:
                self._syncer.close()
            os.close(self._fd)

    def _statistics(self) -> bytes:
        counts = b"".join(_U16.pack(cid) + _U64.pack(n) for cid, n in sorted(self.counts.items()))
        return record(
            OP_STATISTICS,
            _U64.pack(sum(self.counts.values())) + _U16.pack(len(self._schemas)) + _U32.pack(len(self._channels))
            + _U32.pack(0) + _U32.pack(len(self._metadata_indexes)) + _U32.pack(len(self._chunk_indexes))
            + _U64.pack(self.start_time or 0) + _U64.pack(self.end_time or 0) + _U32.pack(len(counts)) + counts,
        )  # fmt: skip
