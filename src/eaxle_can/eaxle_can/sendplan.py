"""The bridge's send timer compiled: for each call of its schedule, the frames due in generated functions.

A send timer's call sends the frames its schedule lists for it (``bridge_node.schedules``). Each
call's frames become three generated functions of ``command`` (the fresh AxleCommand, or None: the
safe setpoints) and ``mode`` (the :class:`~eaxle_can.setpoints.ModeBroadcast`), straight-line code
with no call per frame:

* ``skip`` for a call whose payloads nobody takes (no bus, nobody on the mirror topic): each
  frame's values that vary are read and their clamping counted, each frame counted and its E2E
  counter stepped, so that the counts and every frame built later are what they would have been;
* ``bus`` (with a bus) and ``mirror`` (with a header: every frame also as can_msgs/Frame): each
  frame's payload built and protected, sent, mirrored, in DBC order.

A frame's values are its signal expressions (:mod:`eaxle_can.setpoints`) bound to the command and
folded (:func:`eaxle_can.expressions.bind`): what does not vary (the safe setpoints, a torque
limit, the constant signals) is clamped, rounded and CRC'd once, when the timer is compiled
(:func:`eaxle_can.sendpath.send_lines`); a frame of constants is one of 16 payloads by its counter.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

from eaxle_can.codec import compile_functions
from eaxle_can.dbc import FrameSpec
from eaxle_can.expressions import Binding, bind
from eaxle_can.setpoints import ModeBroadcast
from eaxle_can.transmitter import Transmitter
from eaxle_runtime.messages import AxleCommand, Header

#: The arguments of a call's generated functions that bindings read (``command`` is None without a
#: fresh AxleCommand, when only the ``safe`` bindings are used).
COMMAND_ARG, MODE_ARG = "command", "mode"


class Builder(NamedTuple):
    """What a frame the bridge sends carries: its signal expressions, and their inputs bound.

    ``expressions`` by signal name (:mod:`eaxle_can.setpoints`); ``commanded`` binds their inputs
    while an AxleCommand is fresh, ``safe`` without one. A binding is a constant or the source of
    an expression of :data:`COMMAND_ARG` and :data:`MODE_ARG` (``"command.motor_torque_left"``).
    """

    expressions: Mapping[str, str]
    commanded: Mapping[str, Binding]
    safe: Mapping[str, Binding]


class Planned(NamedTuple):
    """One frame a send timer sends: its CAN ID, DBC name, DLC and signal values with and without a command."""

    frame_id: int
    name: str
    dlc: int
    names: tuple[str, ...]
    commanded: tuple[Binding, ...]
    safe: tuple[Binding, ...]


def plan(frame: FrameSpec, builder: Builder) -> Planned:
    """``frame`` as ``builder`` fills it: every signal's value bound and folded, with and without a command."""
    names = tuple(builder.expressions)

    def bound(bindings: Mapping[str, Binding]) -> tuple[Binding, ...]:
        return tuple(bind(builder.expressions[n], bindings) for n in names)

    return Planned(frame.frame_id, frame.name, frame.dlc, names, bound(builder.commanded), bound(builder.safe))


#: can_msgs/Frame's fields after the header, in the order its stamped builder takes them.
FRAME_FIELDS = ("id", "is_rtr", "is_extended", "is_error", "dlc", "data")


class Outputs(NamedTuple):
    """Where the payloads go: the bus (None: no bus) and the mirror (its publisher and how a can_msgs/Frame is built).

    ``frame`` is the host's stamped builder of can_msgs/Frame (:data:`FRAME_FIELDS`), ``data`` its
    ``data`` of 8 bytes (None: the bytes themselves). ``typed``, the typed classes' Frame (a slotted
    dataclass, the embedded graph's), is built in place instead: every field set, as that builder
    sets them, without the call and its argument tuple.
    """

    send: Callable[[int, bytes], None] | None
    publish: Callable[[Any], None]
    frame: Callable[[Header, Sequence[Any]], Any]
    data: Callable[[bytes], Any] | None
    typed: type[Any] | None = None


#: A call's generated function of the command (None: the safe setpoints) and the mode broadcast.
Call = Callable[[AxleCommand | None, ModeBroadcast], None]


class Slot(NamedTuple):
    """One call's frames: bookkeeping only, sent to the bus only (None without one), sent and mirrored."""

    skip: Call
    bus: Call | None
    mirror: Callable[[AxleCommand | None, ModeBroadcast, Header], None]


def compile_slot(tx: Transmitter, frames: Sequence[Planned], out: Outputs) -> Slot:
    """The generated functions sending ``frames`` (in order) from ``tx``'s counters and counts to ``out``."""
    env: dict[str, Any] = {"SEND": out.send, "PUBLISH": out.publish, "FRAME": out.frame, "DATA": out.data}
    if out.typed is not None:
        fields = sorted(f.name for f in dataclasses.fields(out.typed))
        if fields != sorted(("header", *FRAME_FIELDS)):
            raise ValueError(f"{out.typed.__name__} has the fields {', '.join(fields)}, not can_msgs/Frame's")
        env.update(NEW=object.__new__, TYPED=out.typed)

    def lines(payload: bool, mirror: bool) -> list[str]:
        branches: dict[bool, list[str]] = {True: [], False: []}
        for k, f in enumerate(frames):
            for safe, values in ((True, f.safe), (False, f.commanded)):
                tag = f"{k}s" if safe else f"{k}"
                body, more = tx.send_lines(f.name, f.names, values, tag, payload)
                env.update(more)
                branches[safe] += body + (_outputs(f, f"d{tag}", out, mirror) if payload else [])
        return [
            f"if {COMMAND_ARG} is None:",
            *(f"    {line}" for line in branches[True] or ["pass"]),
            "else:",
            *(f"    {line}" for line in branches[False] or ["pass"]),
        ]

    def function(name: str, args: str, body: list[str]) -> str:
        return f"def {name}({args}):\n" + "".join(f"    {line}\n" for line in body) + "\n"

    source = function("skip", f"{COMMAND_ARG}, {MODE_ARG}", lines(False, False))
    if out.send is not None:
        source += function("bus", f"{COMMAND_ARG}, {MODE_ARG}", lines(True, False))
    source += function("mirror", f"{COMMAND_ARG}, {MODE_ARG}, stamp", lines(True, True))
    compiled = compile_functions(source, "send timer " + " ".join(f.name for f in frames), env)
    return Slot(compiled["skip"], compiled.get("bus"), compiled["mirror"])


def _outputs(frame: Planned, data: str, out: Outputs, mirror: bool) -> list[str]:
    """Source sending the payload in local ``data`` on the bus and, with ``mirror``, publishing its can_msgs/Frame."""
    lines = [f"SEND({frame.frame_id}, {data})"] if out.send is not None else []
    if not mirror:
        return lines
    padded = data if frame.dlc == 8 else f'{data}.ljust(8, b"\\0")'  # can_msgs/Frame's data is uint8[8]
    fields = {"id": repr(frame.frame_id), "is_rtr": "False", "is_extended": "False", "is_error": "False",
              "dlc": repr(frame.dlc), "data": padded if out.data is None else f"DATA({padded})"}  # fmt: skip
    if out.typed is None:
        return [*lines, f"PUBLISH(FRAME(stamp, ({', '.join(fields[n] for n in FRAME_FIELDS)})))"]
    return [*lines, "m = NEW(TYPED)", "m.header = stamp", *(f"m.{n} = {fields[n]}" for n in FRAME_FIELDS), "PUBLISH(m)"]
