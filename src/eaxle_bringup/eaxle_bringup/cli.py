"""``eaxle``: the command line of the eaxle e-axle project.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and a ``run(args)`` that
returns the exit status; errors the user can fix (a bad option, parameter, tooth set, file, a full
disk) print one line naming the option, key or file, what was wrong and what is allowed, and exit
with status 2 (:mod:`eaxle_bringup.errors`). Ctrl-C (SIGINT) ends a command with status 130 and SIGTERM (``kill``,
``timeout``, systemd, ``docker stop``) with 143, without a traceback and with any bag finalized;
the signals are handled from the first instant, before the commands' modules are imported.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import typing
from collections.abc import Iterator, Sequence
from types import FrameType

from eaxle_bringup.errors import EXIT_INTERRUPTED, EXIT_TERMINATED, EXIT_USAGE, Terminated


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (argparse prints the usage first)."""

    def error(self, message: str) -> typing.NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    """The full argument parser (also used to render ``--help``)."""
    from eaxle_bringup import analyze_cmd, bag_cmd, can_cmd, design_cmd, graph_cmd, modal_cmd, run_cmd, sweep_cmd

    top = OneLineParser(
        prog="eaxle",
        description=(
            "Reconfigurable dual-motor compound-planetary e-axle (Liu et al., Actuators 2026, 15, 268): "
            "mechanism design, closed-loop simulation, analysis, CAN tools and sweeps."
        ),
    )
    sub = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for cmd in (design_cmd, modal_cmd, run_cmd, analyze_cmd, bag_cmd, graph_cmd, can_cmd, sweep_cmd):
        cmd.add_parser(sub)
    return top


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise Terminated


@contextlib.contextmanager
def _sigterm_raises() -> Iterator[None]:
    """SIGTERM raises :class:`Terminated` inside the block (as SIGINT raises KeyboardInterrupt)."""
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``eaxle`` console script."""
    name = "eaxle"
    with _sigterm_raises():
        try:
            from eaxle_bringup.errors import message, user_errors

            try:
                args = parser().parse_args(argv)
            except SystemExit as exc:  # --help, or a usage error already printed
                return exc.code if isinstance(exc.code, int) else EXIT_USAGE
            name = f"eaxle {args.command}"
            try:
                return int(args.handler(args))
            except BrokenPipeError:
                raise
            except user_errors() as exc:
                print(f"{name}: error: {message(exc)}", file=sys.stderr)
                return EXIT_USAGE
        except KeyboardInterrupt:
            print(f"{name}: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        except Exception as exc:
            # Ctrl-C inside a compiled module's import comes out as an ImportError caused by it
            if not _caused_by(exc, KeyboardInterrupt):
                raise
            print(f"{name}: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        except Terminated:
            print(f"{name}: terminated", file=sys.stderr)
            return EXIT_TERMINATED
        except BrokenPipeError:  # output piped into head & co.
            sys.stderr.close()
            return 0


def _caused_by(exc: BaseException, kind: type[BaseException]) -> bool:
    """True when ``exc`` or an exception it was raised from or during (its chain) is a ``kind``."""
    seen: set[int] = set()
    at: BaseException | None = exc
    while at is not None and id(at) not in seen:
        if isinstance(at, kind):
            return True
        seen.add(id(at))
        at = at.__cause__ or at.__context__
    return False


if __name__ == "__main__":
    sys.exit(main())
