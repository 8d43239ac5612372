"""The generated send code: byte for byte and count for count the per-frame send path it replaces.

``sendpath.send_lines`` with some values constant (folded when generated) against the frame's
``sender``/``skipper`` on the same values, over every frame of the bus; the bridge's compiled send
timer (``sendplan``) against the per-frame path of its builders' values (``setpoints.*_values`` into
``Transmitter.sender``/``skipper``), over commands of every kind, the safe setpoints and every way a
call goes out (skipped, to the bus, mirrored).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_can.bridge_node import BridgeNode
from eaxle_can.dbc import BRIDGE_NODE, BusSpec, FrameSpec
from eaxle_can.expressions import Binding
from eaxle_can.sendplan import FRAME_FIELDS, Outputs, compile_slot, plan
from eaxle_can.setpoints import (
    CLUTCH_SETPOINTS,
    CLUTCH_SIGNALS,
    MODE,
    MODE_SIGNALS,
    MOTOR_SETPOINTS,
    MOTOR_SIGNALS,
    SAFE,
    ModeBroadcast,
    clutch_values,
    mode_values,
    motor_values,
)
from eaxle_can.transmitter import Transmitter
from eaxle_runtime.graph import Graph
from eaxle_runtime.messages import AxleCommand, Frame

from .strategies import send_value, send_values


def _lines_function(
    tx: Transmitter, frame: FrameSpec, values: Sequence[Binding], payload: bool
) -> Callable[[Sequence[float]], Any]:
    """``send_lines`` of ``frame`` as a function of the values that vary (read from its argument ``given``)."""
    lines, env = tx.send_lines(frame.name, [s.name for s in frame.data_signals], values, "t", payload)
    source = "def f(given):\n" + "".join(f"    {line}\n" for line in lines) + ("    return dt\n" if payload else "")
    exec(source, env)
    return env["f"]  # type: ignore[no-any-return]


@settings(max_examples=400)
@given(data=st.data())
def test_send_lines_with_constants_are_the_frames_send_path(bus: BusSpec, data: st.DataObject) -> None:
    """Any signals constant (clamped, rounded and CRC'd when generated), the rest read at run time: the same bytes."""
    frame = data.draw(st.sampled_from(bus.frames))
    fixed = data.draw(st.lists(send_values(frame)), label="constants")[:1]
    constant = data.draw(st.sets(st.integers(0, len(frame.data_signals) - 1))) if fixed else set()
    tx, reference = Transmitter(bus, [frame.sender]), Transmitter(bus, [frame.sender])
    names = [s.name for s in frame.data_signals]
    given_sources = [fixed[0][i] if i in constant else f"given[{i}]" for i in range(len(names))]
    send, skip = (_lines_function(tx, frame, given_sources, payload) for payload in (True, False))
    ref_send, ref_skip = reference.sender(frame.name, names), reference.skipper(frame.name, names)
    for _ in range(4):
        values = data.draw(send_values(frame))
        full = [fixed[0][i] if i in constant else values[i] for i in range(len(names))]
        if data.draw(st.booleans(), label="payload"):
            assert send(values) == ref_send(full)
        else:
            skip(values)
            ref_skip(full)
        assert (tx.sent(frame.name), tx.clamped) == (reference.sent(frame.name), reference.clamped)
    assert send(values) == ref_send(full)  # and the counter stepped alike


def _reference(tx: Transmitter, limit: float) -> Callable[[AxleCommand | None, ModeBroadcast, str], list[Any]]:
    """The per-frame path the send timer replaces: each frame's values from ``setpoints``, its sender or skipper."""

    def motor(side: str) -> Callable[[AxleCommand | None, ModeBroadcast], tuple[float, ...]]:
        torque = f"motor_torque_{side}"

        def values(c: AxleCommand | None, m: ModeBroadcast) -> tuple[float, ...]:
            if c is None:
                return motor_values(getattr(SAFE, torque), limit, SAFE.motors_enabled)
            return motor_values(getattr(c, torque), limit, True)

        return values

    def clutch(c: AxleCommand | None, m: ModeBroadcast) -> tuple[float, ...]:
        sp: Any = SAFE if c is None else c  # the same clutch_* fields
        return clutch_values(sp.clutch_lock_c1, sp.clutch_lock_c2, sp.clutch_normal_force_c1, sp.clutch_normal_force_c2)

    frames = [
        (MOTOR_SETPOINTS["left"], MOTOR_SIGNALS, motor("left")),
        (MOTOR_SETPOINTS["right"], MOTOR_SIGNALS, motor("right")),
        (CLUTCH_SETPOINTS, CLUTCH_SIGNALS, clutch),
        (MODE, MODE_SIGNALS, lambda c, m: mode_values(m)),
    ]
    senders = [(name, tx.sender(name, names), tx.skipper(name, names), values) for name, names, values in frames]
    ids = {f.name: f.frame_id for f in tx.frames()}

    def call(command: AxleCommand | None, mode: ModeBroadcast, how: str) -> list[Any]:
        out: list[Any] = []
        for name, send, skip, values in senders:
            v = values(command, mode)
            if how == "skip":
                skip(v)
                continue
            payload = send(v)
            out.append(("bus", ids[name], payload))
            if how == "mirror":
                out.append(("mirror", "stamp", (ids[name], False, False, False, 8, payload)))
        return out

    return call


def _commands(bus: BusSpec) -> st.SearchStrategy[AxleCommand]:
    """AxleCommands of every kind the send path meets: on and off the grid, ties, range ends, outside, NaN."""
    torque = send_value(bus.frame(MOTOR_SETPOINTS["left"]).signal("TorqueCommand"))
    force = send_value(bus.frame(CLUTCH_SETPOINTS).signal("NormalForceC1"))
    return st.builds(
        AxleCommand,
        motor_torque_left=torque,
        motor_torque_right=torque,
        clutch_normal_force_c1=force,
        clutch_normal_force_c2=force,
        clutch_lock_c1=st.booleans(),
        clutch_lock_c2=st.booleans(),
    )


MODES = st.builds(ModeBroadcast, *(st.integers(-2, 8) for _ in range(4)), st.booleans())


def _mirrored(msg: Any) -> tuple[Any, ...]:
    """A published mirror as (header, fields): a typed Frame built in place, or the builder's (header, fields)."""
    if isinstance(msg, Frame):
        return (msg.header, tuple(getattr(msg, n) for n in FRAME_FIELDS))
    return tuple(msg)


@pytest.mark.parametrize("typed", [None, Frame])  # built by the host's builder, or the typed class in place
@pytest.mark.parametrize("limit", [None, 25.0])  # the shipped 21 N·m, and one beyond the DBC range (clamped)
def test_the_send_timer_is_the_per_frame_path(bus: BusSpec, limit: float | None, typed: type[Frame] | None) -> None:
    overrides: dict[str, Any] = {"bridge.interface": "none"}
    if limit is not None:
        overrides["bridge.axle.motor.t_max"] = limit
    with Graph(overrides=overrides) as g:
        node = g.add(BridgeNode)
    builders, t_max = node.builders(), node.axle.motor.t_max
    assert t_max == (limit or 21.0)

    commands = _commands(bus)

    @settings(max_examples=150, deadline=None)
    @given(data=st.data())
    def check(data: st.DataObject) -> None:
        tx, reference = Transmitter(bus, [BRIDGE_NODE]), Transmitter(bus, [BRIDGE_NODE])
        frames = [plan(f, builders[f.name]) for f in bus.sent_by(BRIDGE_NODE)]
        got: list[Any] = []
        slot = compile_slot(
            tx,
            frames,
            Outputs(
                lambda frame_id, payload: got.append(("bus", frame_id, payload)),
                lambda msg: got.append(("mirror", *_mirrored(msg))),
                lambda header, fields: (header, tuple(fields)),
                None,
                typed,
            ),
        )
        expected = _reference(reference, t_max)
        for _ in range(6):
            command = data.draw(st.one_of(st.none(), commands))
            mode = data.draw(MODES)
            how = data.draw(st.sampled_from(["skip", "bus", "mirror"]))
            got.clear()
            if how == "skip":
                slot.skip(command, mode)
            elif how == "bus":
                assert slot.bus is not None
                slot.bus(command, mode)
            else:
                slot.mirror(command, mode, "stamp")  # type: ignore[arg-type]
            assert got == expected(command, mode, how)
            assert tx.clamped == reference.clamped
            assert all(tx.sent(f.name) == reference.sent(f.name) for f in frames)

    check()


def test_without_a_bus_a_call_has_no_bus_function(bus: BusSpec) -> None:
    tx = Transmitter(bus, [BRIDGE_NODE])
    with Graph(overrides={"bridge.interface": "none"}) as g:
        builders = g.add(BridgeNode).builders()
    frames = [plan(f, builders[f.name]) for f in bus.sent_by(BRIDGE_NODE)]
    slot = compile_slot(tx, frames, Outputs(None, lambda msg: None, lambda header, fields: None, None))
    assert slot.bus is None
    with pytest.raises(ValueError, match="not can_msgs/Frame's"):
        compile_slot(tx, frames, Outputs(None, print, print, None, AxleCommand))
    slot.skip(None, ModeBroadcast())
    assert all(tx.sent(f.name) == 1 for f in frames)
