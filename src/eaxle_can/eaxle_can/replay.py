"""Replay and export the CAN frames of a recorded run.

A run's bag holds the bridge's frames as can_msgs/Frame on ``/eaxle/can/tx`` (and what it heard on
``/eaxle/can/rx``). :func:`replay` sends them on a python-can bus with their original timing
(``can.MessageSync``, optionally faster or slower, optionally looping) and returns a timing summary;
:func:`export` writes them with python-can's writers, chosen by suffix: ``.log`` (candump; can-utils'
``log2asc`` converts it too), ``.asc``, ``.blf``, ``.csv``, ``.trc``, ….

``python -m eaxle_can.replay replay RUN --interface socketcan --channel vcan0 [--rate 1.0] [--loop]``
``python -m eaxle_can.replay export RUN out.log|out.asc|out.blf``

A cut or corrupt bag is read as ``eaxle analyze`` reads it: its readable frames are exported or
replayed, one line says what is missing, and the exit status is 1.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

import can
from can.io.logger import MESSAGE_WRITERS

from eaxle_analysis.bagread import BagError, read_bag
from eaxle_can.bus import BusError, open_bus
from eaxle_params import argtypes
from eaxle_runtime.interface import CAN_RX, CAN_TX

TX = CAN_TX.name
RX = CAN_RX.name
CAN_FRAME = CAN_TX.typename


#: the can_msgs/Frame fields a frame is rebuilt from
FIELDS = ("id", "is_extended", "is_rtr", "is_error", "dlc", "data")


@dataclasses.dataclass(frozen=True)
class Frames:
    """The frames read from a bag, and why they may be only part of what it held."""

    messages: list[can.Message]
    damage: str | None = None  # the bag is cut short or corrupt (as ``eaxle analyze`` says); None: sound


def read_frames(bag: str | Path, topics: Iterable[str] = (TX,)) -> Frames:
    """The can_msgs/Frame messages of ``topics`` in ``bag`` as ``can.Message`` in time order, stamped in s.

    The bag is read as ``eaxle analyze`` reads it (:func:`eaxle_analysis.bagread.read_bag`): a cut or
    corrupt bag gives the frames up to the damage, and :attr:`Frames.damage` says what is missing.
    Raises :class:`~eaxle_analysis.bagread.BagError` for what is no bag at all, ValueError for a bag
    without frames on ``topics``.
    """
    wanted = sorted(set(topics))
    read = read_bag(bag, dict.fromkeys(wanted, FIELDS))
    tables = [read.tables[t] for t in wanted if t in read.tables and read.tables[t].typename == CAN_FRAME]
    if not tables:
        found = ", ".join(sorted(read.topics)) or "none"
        raise ValueError(f"{bag}: no {CAN_FRAME} on {', '.join(wanted)} (topics: {found})")
    messages = [
        can.Message(
            timestamp=int(tab.t_ns[i]) / 1e9,
            arbitration_id=int(tab["id"][i]),
            is_extended_id=bool(tab["is_extended"][i]),
            is_remote_frame=bool(tab["is_rtr"][i]),
            is_error_frame=bool(tab["is_error"][i]),
            dlc=int(tab["dlc"][i]),
            data=bytes(tab["data"][i][: int(tab["dlc"][i])]),
        )
        for tab in tables
        for i in range(len(tab))
    ]
    messages.sort(key=lambda m: m.timestamp)
    return Frames(messages, read.truncated)


def export(messages: Iterable[can.Message], out: str | Path) -> int:
    """Write ``messages`` to ``out`` (the format by its suffix); the number written."""
    count = 0
    with can.Logger(str(out)) as writer:
        for msg in messages:
            writer.on_message_received(msg)
            count += 1
    return count


@dataclasses.dataclass(frozen=True)
class ReplaySummary:
    """How closely the replay kept the recorded timing (send time vs. scheduled time)."""

    frames: int
    duration: float
    errors: tuple[float, ...]

    def percentile(self, q: float) -> float:
        """The ``q`` quantile (0…1) of the timing error, s."""
        if not self.errors:
            return math.nan
        ordered = sorted(self.errors)
        return ordered[min(len(ordered) - 1, math.ceil(q * len(ordered)) - 1)]

    def text(self) -> str:
        """One line for the terminal."""
        return (
            f"{self.frames} frames in {self.duration:.3f} s; timing error p50 {self.percentile(0.5) * 1e3:.3f} ms, "
            f"p99 {self.percentile(0.99) * 1e3:.3f} ms, max {max(self.errors, default=math.nan) * 1e3:.3f} ms"
        )


def scaled(messages: Iterable[can.Message], rate: float) -> Iterator[can.Message]:
    """``messages`` with their timestamps compressed by ``rate`` (2.0: twice as fast)."""
    t0: float | None = None
    for msg in messages:
        t0 = msg.timestamp if t0 is None else t0
        msg.timestamp = t0 + (msg.timestamp - t0) / rate
        yield msg


def replay(
    bus: can.BusABC,
    messages: Iterable[can.Message],
    progress: Callable[[int, float], None] | None = None,
) -> ReplaySummary:
    """Send ``messages`` on ``bus`` with their recorded timing; ``progress(frames, elapsed_s)`` now and then.

    Give a list read beforehand (:func:`bag_frames` into memory, ≈0.5 kB per frame): reading a bag
    lazily while sending delays frames by as much as the decoding of a chunk takes.
    """
    errors: list[float] = []
    start = time.perf_counter()
    t0: float | None = None
    for msg in can.MessageSync(messages, timestamps=True, skip=3600.0):
        now = time.perf_counter()
        t0 = msg.timestamp if t0 is None else t0
        bus.send(msg)
        errors.append(abs((now - start) - (msg.timestamp - t0)))
        if progress is not None and len(errors) % 1000 == 0:
            progress(len(errors), now - start)
    return ReplaySummary(frames=len(errors), duration=time.perf_counter() - start, errors=tuple(errors))


def add_commands(sub: Any) -> None:
    """Add ``replay`` and ``export`` to an argparse subparsers object (``eaxle can`` and ``-m`` share them)."""
    rp = sub.add_parser(
        "replay",
        help="send a run's frames on a bus with their original timing",
        description="Send the CAN frames a run recorded on /eaxle/can/tx with their original timing "
        "(python-can MessageSync); prints progress and a timing summary (p50/p99 error).",
    )
    rp.add_argument("run", type=Path, help="the run's bag folder")
    rp.add_argument("--interface", default="socketcan", help="python-can interface (default socketcan)")
    rp.add_argument("--channel", default="vcan0", help="python-can channel (default vcan0)")
    rp.add_argument(
        "--bitrate", type=argtypes.integer(above=0), default=1_000_000, help="bit/s, > 0 (default 1000000, the DBC's)"
    )
    rp.add_argument(
        "--rate", type=argtypes.positive, default=1.0, help="playback speed factor, > 0 (default 1.0: recorded timing)"
    )
    rp.add_argument("--loop", action="store_true", help="start over at the end until Ctrl-C")
    rp.add_argument("--topic", action="append", help=f"Frame topics to send (default {TX})")
    ex = sub.add_parser(
        "export",
        help="write a run's frames as a candump .log, .asc, .blf, … file",
        description="Write the CAN frames of a run with python-can's writers; the suffix picks the format "
        "(.log candump, .asc Vector ASCII, .blf Vector binary, .csv, .trc, …).",
    )
    ex.add_argument("run", type=Path, help="the run's bag folder")
    ex.add_argument("out", type=Path, help="output file; its suffix selects the format")
    ex.add_argument("--topic", action="append", help=f"Frame topics to write (default {TX})")


def run(args: argparse.Namespace, prog: str = "python -m eaxle_can.replay") -> int:
    """Carry out ``replay`` or ``export`` as parsed by :func:`add_commands`.

    As ``eaxle analyze`` does with a bag: one line on stderr (after ``prog``) and exit status 1 for
    what is no bag or holds no frames, and for a cut or corrupt bag, whose readable frames are still
    exported or replayed. Bad options raise ValueError.
    """
    topics = args.topic or [TX]
    if args.can_command == "export":
        _check_suffix(args.out)
    try:
        # read the whole run first: decoding bag chunks while sending would delay frames by up to 0.1 s
        frames = read_frames(args.run, topics)
    except (BagError, ValueError) as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 1
    if args.can_command == "export":
        done = f"{export(frames.messages, args.out)} frames written to {args.out}"
        print(done)
    else:
        done = _replay(args, frames.messages)
    if frames.damage is not None:
        print(f"{prog}: {args.run}: {frames.damage}; {done} (the readable part)", file=sys.stderr)
        return 1
    return 0


def _check_suffix(out: Path) -> None:
    """Refuse an export file whose suffix names no python-can writer (``.log.gz``: compressed ``.log``)."""
    suffixes = [x.lower() for x in out.suffixes]
    kind = suffixes[-2] if suffixes[-1:] == [".gz"] and len(suffixes) > 1 else "".join(suffixes[-1:])
    writers = ", ".join(sorted(MESSAGE_WRITERS))
    if out.is_dir():
        raise ValueError(f"{out} is a directory; give a file name ending in one of {writers}")
    if kind not in MESSAGE_WRITERS:
        what = kind or "suffix-less"
        raise ValueError(f"{out}: python-can writes no {what} file; give one of {writers} (.gz compresses)")


def _replay(args: argparse.Namespace, messages: list[can.Message]) -> str:
    """Send ``messages`` as ``args`` asks (rate, bus, loop); the summary line of the last pass."""
    frames = list(scaled(messages, args.rate))
    try:
        bus = open_bus(args.interface, args.channel, args.bitrate)
    except BusError as exc:
        raise ValueError(f"--{exc}") from None
    if bus is None:
        raise ValueError(f"--interface {args.interface!r}: replay needs a bus; give a python-can interface")
    shown = False

    def report(frames: int, elapsed: float) -> None:
        nonlocal shown
        shown = True
        print(f"\r{frames} frames, {elapsed:.1f} s", end="", file=sys.stderr, flush=True)

    try:
        while True:
            summary = replay(bus, frames, report)
            if shown:
                print(file=sys.stderr)
            print(summary.text())
            if not args.loop:
                return summary.text()
    finally:
        bus.shutdown()


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m eaxle_can.replay replay|export …`` (the same commands as ``eaxle can``)."""
    parser = argparse.ArgumentParser(prog="python -m eaxle_can.replay", description=__doc__.split("\n\n")[0])
    add_commands(parser.add_subparsers(dest="can_command", required=True))
    args = parser.parse_args(argv)
    try:
        return run(args)
    except ValueError as exc:
        parser.error(str(exc))
    except KeyboardInterrupt:  # the end of a --loop
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
