"""``eaxle can replay|export``: a recorded run's CAN frames to a bus or a log file."""

from __future__ import annotations

import argparse
import contextlib
from typing import Any

from eaxle_bringup.errors import UserError, writing
from eaxle_can import replay


def add_parser(sub: Any) -> None:
    """Register ``can`` with its ``replay`` and ``export`` commands (defined in eaxle_can.replay)."""
    p = sub.add_parser(
        "can",
        help="replay a recorded run's CAN frames on a bus, or export them as .log/.asc/.blf",
        description="The frames the bridge sent during a run (/eaxle/can/tx in the bag): replay them on a "
        "python-can bus with their original timing (vcan0 with --interface socketcan --channel vcan0), or "
        "export them with python-can's writers; `log2asc` (can-utils) converts a candump .log.",
    )
    replay.add_commands(p.add_subparsers(dest="can_command", required=True, metavar="replay|export"))
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Dispatch to replay or export."""
    try:
        with writing(args.out) if args.can_command == "export" else contextlib.nullcontext():
            return replay.run(args, prog=f"eaxle can {args.can_command}")
    except ValueError as exc:
        raise UserError(str(exc)) from exc
