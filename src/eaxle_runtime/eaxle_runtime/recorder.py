"""The rosbag2 recorder of the embedded graph.

It writes what ``ros2 bag record -s mcap`` writes: a bag folder with ``metadata.yaml`` version 9
and one uncompressed MCAP file, CDR messages, ros2msg schemas, each channel's offered QoS and RIHS01
type hash, stamped in simulated time (README.md, "Recording and crashes").

Cheap: a published message is only kept (with its time) until its chunk is written; then each
topic's messages are serialized in one loop, each with its MCAP record framing by one compiled
``struct`` call (:mod:`eaxle_runtime.cdr`), and the records of 50 ms of simulated time go to the
file as one chunk with its message indexes (:mod:`eaxle_runtime.mcapwriter`). In the running
closed loop that costs the graph's thread about a third less than serializing each message as it
is published, in between the nodes' code (README.md, "Tests and benchmarks"). A message is a value
(the embedded graph's contract, ``src/eaxle_runtime/README.md``): nothing changes it once it is
published, so the bytes are those of the message when it was published.

Crash-safe: the run information (:meth:`Recorder.set_custom_data`) is an MCAP metadata record
written the moment it is set, and a chunk is written at least every :attr:`Recorder.FLUSH_NS` of
simulated time, so a run killed outright (SIGKILL, the OOM killer) leaves a file that says what
it is and holds everything but its last 50 ms; ``eaxle bag recover`` finishes such a file. A
background thread has the disk store what was written (``fdatasync``) at most every 0.1 s of wall time.

Complete: at :meth:`Recorder.close` the per-topic counts published by the graph, written to the
file and listed in ``metadata.yaml`` must agree, or :class:`RecorderError` names the topics that
differ. The bag is finalized however a run ends: normal end, an exception in a node (the graph's
close hooks run), SIGINT or SIGTERM (the graph stops cleanly; both are held off while the bag is
being finalized), an exception escaping the program (an ``atexit`` hook).
"""

from __future__ import annotations

import atexit
import contextlib
import dataclasses
import shutil
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Iterator
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

from eaxle_runtime import bagmeta
from eaxle_runtime.cdr import Head, compile_serializer
from eaxle_runtime.graph import Deadline, Log
from eaxle_runtime.mcapwriter import McapWriter, message_prefix
from eaxle_runtime.msgs import MessageTypes


class RecorderError(RuntimeError):
    """The bag cannot be written, or it does not hold every published message."""


def library() -> str:
    """The MCAP header's library string: this package and its version."""
    try:
        return f"eaxle_runtime {importlib_metadata.version('eaxle_runtime')}"
    except importlib_metadata.PackageNotFoundError:
        return "eaxle_runtime"


def _record_head(channel_id: int) -> Head:
    """The MCAP message record framing of ``channel_id``: opcode, length, channel, sequence, then both times."""
    return Head(lambda size: message_prefix(channel_id, size), "QQ")


@dataclasses.dataclass
class _Pending:
    """One channel's messages and their times since the last chunk, and its record serializer."""

    channel_id: int
    topic: str
    serialize: Callable[..., bytes]  # serialize(msg, log time, publish time): the whole MCAP record
    messages: list[Any] = dataclasses.field(default_factory=list)
    times: list[int] = dataclasses.field(default_factory=list)

    def records(self, refused: list[str]) -> tuple[int, list[bytes], list[int]]:
        """The channel id, the records and their log times; a message that cannot be serialized is left out.

        Such a message (a value ``struct`` refuses, e.g. None for a float) is named in ``refused``;
        the per-topic counts then tell that the bag lacks it.
        """
        times = self.times
        try:
            return self.channel_id, list(map(self.serialize, self.messages, times, times)), times
        except Exception:  # find which; the others are written
            pass
        kept: tuple[list[bytes], list[int]] = ([], [])
        for msg, t_ns in zip(self.messages, times, strict=True):
            try:
                kept[0].append(self.serialize(msg, t_ns, t_ns))
            except Exception as exc:  # any error of a bad value, reported by the recorder
                refused.append(f"the {self.topic} message at t = {t_ns} ns: {type(exc).__name__}: {exc}")
                continue
            kept[1].append(t_ns)
        return self.channel_id, *kept

    def clear(self) -> None:
        self.messages.clear()
        self.times.clear()


@dataclasses.dataclass
class TopicCount:
    """Per-topic completeness: published by the graph, written to the bag, listed in metadata."""

    topic: str
    published: int
    recorded: int
    in_metadata: int

    @property
    def complete(self) -> bool:
        return self.published == self.recorded == self.in_metadata


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT and SIGTERM wait (are blocked) inside the block; a pending one is handled right after it."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "pthread_sigmask"):
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


class Recorder:
    """Record every topic of a graph (or the given ones) into a rosbag2 MCAP bag at ``path``."""

    FLUSH_NS = 50_000_000  # a chunk is written at least every 50 ms of simulated time

    def __init__(
        self,
        path: str | Path,
        types: MessageTypes,
        topics: Iterable[str] | None = None,
        overwrite: bool = False,
        sync: bool = True,
    ) -> None:
        self.path = Path(path)
        self.types = types
        self.wanted = None if topics is None else set(topics)
        self._prepare(overwrite)
        self.file = self.path / f"{self.path.name}.mcap"
        try:
            self._mcap = McapWriter(self.file, library(), sync=sync)
        except OSError as exc:
            raise RecorderError(f"cannot create {self.file}: {exc.strerror or exc}") from exc
        self._topics: list[Any] = []  # the graph's Topic objects, channel id = index + 1
        self._logged: list[Any] = []  # the topics this recorder's logs keep
        self._entries: list[tuple[str, str, dict[str, Any], str]] = []  # name, type, QoS profile, hash
        self._schemas: dict[str, int] = {}
        self._pending: list[_Pending] = []  # per channel, in channel id order
        self._deadline = Deadline(self.FLUSH_NS, self._flush)  # the next chunk is due at the first message after
        self._custom: dict[str, str] = {}
        self._graph: Any = None
        self._failure: OSError | None = None
        self._refused: list[str] = []  # the messages that could not be serialized
        self._closed = False
        self.counts: list[TopicCount] = []
        atexit.register(self._at_exit)  # a bag left open by an error still gets finalized

    def _prepare(self, overwrite: bool) -> None:
        """Make ``path`` an empty folder: created, found empty, or an old bag replaced with ``overwrite``."""
        if self.path.is_dir() and not any(self.path.iterdir()):
            return
        if self.path.exists() and not self.path.is_dir():
            raise RecorderError(f"{self.path} is not a folder (a regular file); give a new or empty folder for the bag")
        if self.path.exists():
            if not overwrite:
                raise RecorderError(f"{self.path} exists and is not empty; refusing to overwrite it (use --overwrite)")
            bag = (self.path / "metadata.yaml").exists() or (self.path / f"{self.path.name}.mcap").exists()
            if not (self.path.is_dir() and bag):
                raise RecorderError(f"{self.path} exists and is not a rosbag2 bag folder; not deleting it")
            shutil.rmtree(self.path)
        try:
            self.path.mkdir(parents=True)
        except OSError as exc:
            raise RecorderError(f"cannot create the bag folder {self.path}: {exc.strerror or exc}") from exc

    # ---- graph side ---------------------------------------------------------------------------
    def attach(self, graph: Any) -> None:
        """Record ``graph``'s topics from now on and finalize the bag when the graph closes."""
        self._graph = graph
        graph.on_topic(self._add_topic)
        graph.at_close(self.close)

    def _add_topic(self, top: Any) -> None:
        if self._closed or (self.wanted is not None and top.name not in self.wanted):
            return
        channel_id = len(self._topics) + 1
        schema_id = self._schemas.get(top.typename)
        msgdef = self.types.msgdef(top.typename)
        type_hash = self.types.hash(top.typename)
        profile = bagmeta.qos_profile(top.qos)
        try:
            if schema_id is None:
                schema_id = self._schemas[top.typename] = len(self._schemas) + 1
                self._mcap.add_schema(schema_id, top.typename, "ros2msg", msgdef.encode())
            self._mcap.add_channel(
                channel_id,
                schema_id,
                top.name,
                "cdr",
                {"offered_qos_profiles": bagmeta.qos_text([profile]), "topic_type_hash": type_hash},
            )
        except OSError as exc:
            raise RecorderError(f"{self.file}: cannot write: {exc.strerror or exc}") from exc
        self._topics.append(top)
        self._entries.append((top.name, top.typename, profile, type_hash))
        serialize = compile_serializer(self.types.store, top.typename, _record_head(channel_id))
        pending = _Pending(channel_id, top.name, serialize)
        self._pending.append(pending)
        self._graph.keep_log(top, Log(pending.messages, pending.times, self._deadline))
        self._logged.append(top)

    def _flush(self, t_ns: int | None = None) -> None:
        """Write the pending messages as one chunk (``t_ns``: the time of the last of them).

        From a publish (``t_ns`` given: the deadline), a message that could not be serialized stops
        the run here: :class:`RecorderError` names it (the publishing callback fails, as it would
        have serializing the message itself).
        """
        if t_ns is not None:
            self._deadline.at = t_ns + self.FLUSH_NS
        refused = len(self._refused)
        try:
            if self._failure is None:
                self._mcap.write_chunk([pending.records(self._refused) for pending in self._pending])
        except OSError as exc:
            self._fail(exc)
        finally:
            for pending in self._pending:
                pending.clear()
        if t_ns is not None and len(self._refused) > refused:
            raise RecorderError(f"{self.file}: cannot serialize {'; '.join(self._refused[refused:])}")

    def _fail(self, exc: OSError) -> None:
        """Writing failed (a full disk): stop recording and stop the run; :meth:`close` reports it."""
        self._failure = exc
        self._detach()
        if self._graph is not None:
            self._graph.request_stop(f"the bag writer failed: {exc.strerror or exc}")

    def _detach(self) -> None:
        """Take the recorder's logs off their topics (the sinks stay)."""
        for top in self._logged:
            self._graph.keep_log(top, None)
        self._logged.clear()

    def set_custom_data(self, key: str, value: str) -> None:
        """A key/value string of metadata.yaml's custom_data (run information), in the MCAP file at once."""
        if not isinstance(value, str):
            raise RecorderError(f"custom_data {key!r} must be a string, got {type(value).__name__}")
        self._custom[key] = value
        try:
            self._mcap.add_metadata(bagmeta.CUSTOM_DATA_RECORD, {key: value})
        except OSError as exc:
            raise RecorderError(f"{self.file}: cannot write: {exc.strerror or exc}") from exc

    # ---- closing ------------------------------------------------------------------------------
    def _at_exit(self) -> None:
        if not self._closed:
            try:
                self.close()
            except RecorderError as exc:
                print(f"eaxle recorder: {exc}", file=sys.stderr)

    def close(self) -> list[TopicCount]:
        """Finalize the bag, then check that it holds every published message. Idempotent."""
        if self._closed:
            return self.counts
        self._closed = True
        atexit.unregister(self._at_exit)
        with _signals_held():
            self._detach()
            self._flush()
            if self._failure is None:
                try:
                    self._finish()
                except OSError as exc:
                    self._failure = exc
            if self._failure is not None:
                self._mcap.abort()
                raise RecorderError(f"{self.file}: cannot write: {self._failure.strerror or self._failure}")
        self.counts = self._check()
        return self.counts

    def _finish(self) -> None:
        """The rosbag2 metadata record, the MCAP summary, then metadata.yaml."""
        written = self._mcap.counts
        entries = [
            bagmeta.TopicEntry(name, typename, (profile,), type_hash, written.get(i + 1, 0))
            for i, (name, typename, profile, type_hash) in enumerate(self._entries)
        ]
        doc = bagmeta.document(
            self.file.name, entries, self._mcap.start_time or 0, self._mcap.end_time or 0, self._custom
        )
        self._mcap.add_metadata(bagmeta.ROSBAG2_RECORD, {"serialized_metadata": bagmeta.serialized(doc)})
        self._mcap.close()
        bagmeta.write(self.path, doc)

    def _check(self) -> list[TopicCount]:
        meta = bagmeta.read(self.path)
        listed = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
        written = self._mcap.counts
        counts = [
            TopicCount(top.name, top.published, written.get(i + 1, 0), listed.get(top.name, 0))
            for i, top in enumerate(self._topics)
        ]
        bad = [c for c in counts if not c.complete]
        if bad:
            lines = ", ".join(
                f"{c.topic} published {c.published} recorded {c.recorded} in bag {c.in_metadata}" for c in bad
            )
            why = f" (cannot serialize {'; '.join(self._refused)})" if self._refused else ""
            raise RecorderError(f"{self.path}: messages lost: {lines}{why}")
        return counts

    def summary(self) -> str:
        """The completeness table printed at the end of a run."""
        total = sum(c.recorded for c in self.counts)
        width = max((len(c.topic) for c in self.counts), default=5)
        lines = [f"bag {self.path}: {total} messages on {len(self.counts)} topics, published == recorded"]
        lines += [f"  {c.topic:<{width}}  {c.recorded:>9}" for c in self.counts]
        return "\n".join(lines)
