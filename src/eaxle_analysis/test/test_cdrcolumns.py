"""The column decoder reads exactly what rosbags serialized, for every layout it meets."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_analysis.cdrcolumns import ColumnDecoder, UnknownField, field_paths
from eaxle_runtime.messages import (
    CLASSES,
    AxleState,
    DiagnosticArray,
    DiagnosticStatus,
    Frame,
    Header,
    ModeState,
    Time,
)
from eaxle_runtime.msgs import message_types

TYPES = message_types()
AXLE = AxleState.__msgtype__
MODE = ModeState.__msgtype__
FRAME = Frame.__msgtype__
DIAG = DiagnosticArray.__msgtype__


def header(t_ns: int, frame_id: str = "") -> Header:
    sec, nanosec = divmod(t_ns, 1_000_000_000)
    return Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id=frame_id)

finite = st.floats(allow_nan=False, width=64)
text = st.text(st.characters(exclude_categories=["Cs"], exclude_characters="\x00"), max_size=12)  # UTF-8, NUL-ended


def serialize(typename: str, msg: Any) -> bytes:
    return bytes(TYPES.store.serialize_cdr(msg, typename))


@st.composite
def axle_states(draw: st.DrawFn) -> tuple[str, int, float, bool, float]:
    return (draw(text), draw(st.integers(0, 255)), draw(finite), draw(st.booleans()), draw(finite))


@settings(max_examples=60)
@given(st.lists(axle_states(), min_size=1, max_size=20))
def test_axle_state_fields_equal_what_was_serialized(values: list[tuple[str, int, float, bool, float]]) -> None:
    raws = []
    for frame, mode, torque, locked, energy in values:
        msg = CLASSES[AXLE](header=header(123_456_789, frame),
            mode=mode,
            motor_torque_left=torque,
            clutch_locked_c1=locked,
            clutch_energy_c2=energy,
        )
        raws.append(serialize(AXLE, msg))
    fields = ["header.frame_id", "mode", "motor_torque_left", "clutch_locked_c1", "clutch_energy_c2"]
    cols = ColumnDecoder(TYPES.store, AXLE, fields).decode(raws)
    assert list(cols["header.frame_id"]) == [v[0] for v in values]
    assert cols["mode"].tolist() == [v[1] for v in values]
    assert cols["motor_torque_left"].tolist() == [v[2] for v in values]
    assert cols["clutch_locked_c1"].tolist() == [v[3] for v in values]
    assert cols["clutch_energy_c2"].tolist() == [v[4] for v in values]


@settings(max_examples=60)
@given(st.lists(st.tuples(text, st.integers(0, 4), finite, text), min_size=1, max_size=20))
def test_two_strings_of_any_length(values: list[tuple[str, int, float, str]]) -> None:
    """ModeState: a string in the header and one after the fixed fields move every later offset."""
    raws = [
        serialize(MODE, CLASSES[MODE](header=header(0, f), mode=m, time_in_mode=t, reason=r))
        for f, m, t, r in values
    ]
    cols = ColumnDecoder(TYPES.store, MODE, ["mode", "time_in_mode", "reason", "header.frame_id"]).decode(raws)
    assert cols["mode"].tolist() == [v[1] for v in values]
    assert cols["time_in_mode"].tolist() == [v[2] for v in values]
    assert list(cols["reason"]) == [v[3] for v in values]
    assert list(cols["header.frame_id"]) == [v[0] for v in values]


def test_byte_arrays_and_the_object_fallback() -> None:
    frame = CLASSES[FRAME](id=0x183, dlc=8, data=np.arange(8, dtype=np.uint8))
    cols = ColumnDecoder(TYPES.store, FRAME, ["id", "data", "dlc"]).decode([serialize(FRAME, frame)])
    assert cols["id"].tolist() == [0x183]
    assert cols["data"].tolist() == [list(range(8))]
    # a sequence of messages is outside the fast layout: rosbags decodes it, same answers
    status = DiagnosticStatus(level=2, name="bridge")
    diag = CLASSES[DIAG](header=header(5_000_000_000), status=[status])
    dec = ColumnDecoder(TYPES.store, DIAG, ["header.stamp.sec"])
    assert not dec.fast
    assert dec.decode([serialize(DIAG, diag)])["header.stamp.sec"].tolist() == [5]


def test_unknown_fields_are_refused_and_paths_listed() -> None:
    with pytest.raises(UnknownField, match="no field 'torque'"):
        ColumnDecoder(TYPES.store, AXLE, ["torque"])
    paths = field_paths(TYPES.store, AXLE)
    assert {"header.stamp.sec", "header.frame_id", "shaft_torque_left"} <= paths


def test_special_floats_survive() -> None:
    raws = [serialize(AXLE, CLASSES[AXLE](motor_torque_left=v)) for v in (math.inf, -0.0, 5e-324)]
    out = ColumnDecoder(TYPES.store, AXLE, ["motor_torque_left"]).decode(raws)["motor_torque_left"]
    assert out[0] == math.inf and math.copysign(1.0, out[1]) == -1.0 and out[2] == 5e-324
