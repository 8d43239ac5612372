"""The compiled codec: golden frames, and byte-exact with cantools over every signal's range."""

from __future__ import annotations

import math
import struct
from typing import Any

import cantools.autosar
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_can.codec import EncodeError, FrameCodec, RangeError, SendCounts, codecs
from eaxle_can.dbc import COUNTER_SIGNAL, CRC_SIGNAL, BusSpec, DbcError, SignalSpec
from eaxle_can.e2e import Profile2Protector
from eaxle_can.layout import ROUNDER
from eaxle_can.transmitter import Transmitter

from .strategies import frame_values, send_values

# Golden frames: the first frame each sender transmits (E2E counter 1). Bytes 1–7 follow by hand from
# the DBC layout and scaling (noted per frame); byte 0 is the Profile 2 CRC over bytes 1–7 and data ID
# DataIDList[1], as cantools.autosar.compute_profile2_crc gives it (data IDs: the DBC's, base xor (c << 1) xor
# (c << 2); MotorSetpointsLeft 0x07, ClutchSetpoints 0x05, MotorActual1Right 0x47, MotorActual2Left 0x44,
# ClutchStatusC2 0x87, SupervisorMode 0x84).
GOLDEN = [
    (
        # counter 1 | InverterOn, DcOn, Enable → 0x71; 12.345 N·m → 12345 = 0x3039; ±21 N·m → 0x5208, 0xADF8
        "MotorSetpointsLeft",
        {"InverterOn": 1, "DcOn": 1, "Enable": 1, "ErrorReset": 0, "TorqueCommand": 12.345,
         "TorqueLimitPositive": 21.0, "TorqueLimitNegative": -21.0},
        "9d 71 39 30 08 52 f8 ad",
    ),
    (
        # counter 1 | LockC1, Enable → 0x51; 8000 N / 0.125 → 0xFA00; 1234.5 N → 9876 = 0x2694
        "ClutchSetpoints",
        {"LockC1": 1, "LockC2": 0, "Enable": 1, "ErrorReset": 0, "NormalForceC1": 8000.0, "NormalForceC2": 1234.5},
        "d3 51 00 fa 94 26 00 00",
    ),
    (
        # counter 1 | SystemReady, Derating → 0x91; Quit/DcOn/InverterOn → 0x0F;
        # −18617 rpm → 0xB747; −0.001 N·m → 0xFFFF; 25.5 N·m / 0.1 → 0xFF
        "MotorActual1Right",
        {"SystemReady": 1, "Error": 0, "Warn": 0, "Derating": 1, "QuitDcOn": 1, "DcOn": 1, "QuitInverterOn": 1,
         "InverterOn": 1, "ActualSpeed": -18617, "ActualTorque": -0.001, "TorqueLimit": 25.5},
        "6e 91 0f 47 b7 ff ff ff",
    ),
    (
        # counter 1; 85.3 °C → 853 = 0x0355; −12.5 °C → −125 = 0xFF83; error 1
        "MotorActual2Left",
        {"TempMotor": 85.3, "TempInverter": -12.5, "ErrorInfo": 1},
        "64 01 55 03 83 ff 01 00",
    ),
    (
        # counter 1 | Locked, Fault → 0x61; 0.125 N → 1; 10 mm → 10000 = 0x2710; −40 °C → 0 (offset −40); code 4
        "ClutchStatusC2",
        {"Ready": 0, "Locked": 1, "Fault": 1, "NormalForce": 0.125, "Position": 10.0, "Temperature": -40,
         "FaultCode": 4},
        "b8 61 01 00 10 27 00 04",
    ),
    (
        # counter 1 | Forced → 0x11; MODE_2B = 3, C1 = 1, LOCK = 2, no fault
        "SupervisorMode",
        {"Forced": 1, "Mode": 3, "ActiveClutch": 1, "ClutchState": 2, "Fault": 0},
        "aa 11 03 01 02 00 00 00",
    ),
]  # fmt: skip


@pytest.mark.parametrize(("name", "signals", "expected"), GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_frames(bus: BusSpec, name: str, signals: dict[str, float], expected: str) -> None:
    sender = bus.frame(name).sender
    payload = Transmitter(bus, [sender]).payload(name, signals)
    assert payload.hex(" ") == expected


@pytest.mark.parametrize(("name", "signals", "expected"), GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_frames_decode(bus: BusSpec, name: str, signals: dict[str, float], expected: str) -> None:
    decoded = FrameCodec(bus.frame(name)).decode_map(bytes.fromhex(expected))
    assert decoded == pytest.approx(signals, abs=1e-12)


def _cantools_signals(db: Any, name: str, values: dict[str, float], crc: int = 0, counter: int = 0) -> bytes:
    message = db.get_message_by_name(name)
    return bytes(message.encode({**values, CRC_SIGNAL: crc, COUNTER_SIGNAL: counter}, strict=True))


@settings(max_examples=300)
@given(data=st.data())
def test_encode_is_byte_exact_with_cantools_strict_on_the_raw_grid(db: Any, bus: BusSpec, data: st.DataObject) -> None:
    frame = data.draw(st.sampled_from(bus.frames))
    codec = FrameCodec(frame)
    values = data.draw(frame_values(frame, grid=True))
    ours = codec.encode(values)
    assert bytes(ours) == _cantools_signals(db, frame.name, dict(zip(codec.names, values, strict=True)))


@settings(max_examples=300)
@given(data=st.data())
def test_encode_rounds_off_grid_values_as_cantools_does(db: Any, bus: BusSpec, data: st.DataObject) -> None:
    frame = data.draw(st.sampled_from(bus.frames))
    codec = FrameCodec(frame)
    values = data.draw(frame_values(frame, grid=False))
    assert bytes(codec.encode(values)) == _cantools_signals(db, frame.name, dict(zip(codec.names, values, strict=True)))


@settings(max_examples=300)
@given(data=st.data())
def test_decode_equals_cantools_decode(db: Any, bus: BusSpec, data: st.DataObject) -> None:
    frame = data.draw(st.sampled_from(bus.frames))
    codec = FrameCodec(frame)
    values = data.draw(frame_values(frame, grid=True))
    payload = _cantools_signals(db, frame.name, dict(zip(codec.names, values, strict=True)))
    theirs = db.get_message_by_name(frame.name).decode(payload, decode_choices=False)
    assert codec.decode_map(payload) == {n: theirs[n] for n in codec.names}
    assert codec.decode(payload) == pytest.approx(values, rel=1e-12, abs=1e-12)


@settings(max_examples=200)
@given(data=st.data())
def test_protected_frames_equal_cantools_with_its_profile2_crc(db: Any, bus: BusSpec, data: st.DataObject) -> None:
    frame = data.draw(st.sampled_from(bus.frames))
    assert frame.e2e is not None
    codec = FrameCodec(frame)
    protector = Profile2Protector(frame.e2e)
    protector.counter = data.draw(st.integers(0, 15))
    values = data.draw(frame_values(frame))
    payload = codec.encode(values)
    protector.protect(payload)
    counter = protector.counter
    named = dict(zip(codec.names, values, strict=True))
    unprotected = _cantools_signals(db, frame.name, named, counter=counter)
    crc = cantools.autosar.compute_profile2_crc(unprotected, frame.e2e.data_id_list[counter])
    assert crc is not None
    assert bytes(payload) == _cantools_signals(db, frame.name, named, crc=crc, counter=counter)


def test_encode_refuses_out_of_range_nan_and_wrong_arity(bus: BusSpec) -> None:
    codec = FrameCodec(bus.frame("MotorSetpointsLeft"))
    ok = [1, 1, 1, 0, 0.0, 21.0, -21.0]
    codec.encode(ok)
    with pytest.raises(EncodeError, match=r"TorqueCommand = 21\.1 is outside \[-21, 21\]"):
        codec.encode([1, 1, 1, 0, 21.1, 21.0, -21.0])
    with pytest.raises(EncodeError, match="TorqueLimitPositive = nan"):
        codec.encode([1, 1, 1, 0, 0.0, math.nan, -21.0])
    with pytest.raises(EncodeError, match="takes 7 values"):
        codec.encode(ok[:-1])
    with pytest.raises(EncodeError, match="needs exactly the signals"):
        codec.encode_map({"TorqueCommand": 0.0})


def test_encode_accepts_cantools_tolerance_at_the_range_ends(bus: BusSpec) -> None:
    codec = FrameCodec(bus.frame("MotorSetpointsLeft"))
    # 21 + 1e-10 lies inside cantools' tolerance of |scale|·1e-6 and encodes as 21 N·m
    assert codec.encode([1, 1, 1, 0, 21.0 + 1e-10, 21.0, -21.0]) == codec.encode([1, 1, 1, 0, 21.0, 21.0, -21.0])


def test_decode_strict_refuses_raw_values_outside_the_range(bus: BusSpec) -> None:
    codec = FrameCodec(bus.frame("MotorSetpointsLeft"))
    # TorqueCommand raw 0x7FFF = 32.767 N·m: inside the int16 field, outside [-21, 21]
    data = bytes.fromhex("0071ff7f00000000")
    with pytest.raises(RangeError, match=r"MotorSetpointsLeft\.TorqueCommand"):
        codec.decode(data)
    assert codec.decode(data, strict=False)[4] == pytest.approx(32.767)


def test_the_sender_clamps_into_range_and_counts(bus: BusSpec) -> None:
    codec, counts = FrameCodec(bus.frame("MotorSetpointsLeft")), SendCounts()
    send = codec.sender(Profile2Protector(bus.frame("MotorSetpointsLeft").e2e), counts)  # type: ignore[arg-type]
    data = send([1, 1, 1, 0, 30.0, math.nan, -21.0])
    assert codec.decode(data) == (1, 1, 1, 0, 21.0, 0.0, -21.0) and (counts.sent, counts.clamped) == (1, 2)
    clutch, clutch_counts = FrameCodec(bus.frame("ClutchSetpoints")), SendCounts()
    protector = Profile2Protector(bus.frame("ClutchSetpoints").e2e)  # type: ignore[arg-type]
    data = clutch.sender(protector, clutch_counts)([0, 0, 1, 0, -5.0, 9000.0])
    assert (clutch.decode(data), clutch_counts.clamped) == ((0, 0, 1, 0, 0.0, 8000.0), 2)
    # within cantools' tolerance but outside [min, max]: clamped to the range end, and counted
    send([1, 1, 1, 0, 21.0 + 1e-10, 21.0, -21.0])
    assert (counts.sent, counts.clamped) == (2, 3)


@settings(max_examples=300)
@given(data=st.data())
def test_the_sender_is_encode_then_protect(bus: BusSpec, data: st.DataObject) -> None:
    frame = data.draw(st.sampled_from(bus.frames))
    assert frame.e2e is not None
    codec = FrameCodec(frame)
    counter = data.draw(st.integers(0, 15))
    fast, reference = Profile2Protector(frame.e2e), Profile2Protector(frame.e2e)
    fast.counter = reference.counter = counter
    counts = SendCounts()
    send = codec.sender(fast, counts)
    for _ in range(3):
        values = data.draw(frame_values(frame, grid=False))
        payload = codec.encode(values)
        reference.protect(payload)
        assert send(values) == bytes(payload)
    assert fast.counter == reference.counter and (counts.sent, counts.clamped) == (3, 0)


@settings(max_examples=2000)
@given(
    st.one_of(
        st.floats(-(2.0**31), 2.0**31),
        st.integers(-(2**31), 2**31).map(lambda k: k + 0.5),  # exact ties
        st.integers(-(2**20), 2**20).map(lambda k: math.nextafter(k + 0.5, math.inf)),
        st.integers(-(2**20), 2**20).map(lambda k: math.nextafter(k + 0.5, -math.inf)),
    )
)
def test_the_rounder_gives_round_in_the_low_bits(x: float) -> None:
    """``x + ROUNDER`` read as a double's low 32 bits is ``round(x)`` (ties to even), two's complement."""
    (low,) = struct.unpack("<I4x", struct.pack("<d", x + ROUNDER))
    assert low == round(x) & 0xFFFFFFFF


def _clamped(value: float, s: SignalSpec) -> float:
    """The send path's rule (``README.md``, the bridge node): into [min, max], NaN to the value nearest zero."""
    if math.isnan(value):
        return min(max(0.0, s.minimum), s.maximum)
    return min(max(value, s.minimum), s.maximum)


@settings(max_examples=1000)
@given(data=st.data())
def test_the_send_path_is_byte_exact_with_cantools_and_its_profile2_crc(
    db: Any, bus: BusSpec, data: st.DataObject
) -> None:
    """The compiled send path against cantools alone: limits, scaling, rounding (ties), clamping, counter and CRC."""
    frame = data.draw(st.sampled_from(bus.frames))
    assert frame.e2e is not None
    codec, counts, protector = FrameCodec(frame), SendCounts(), Profile2Protector(frame.e2e)
    protector.counter = data.draw(st.integers(0, 15))
    send = codec.sender(protector, counts)
    for sent in range(1, 4):
        values = data.draw(send_values(frame))
        before = counts.clamped
        payload = send(values)
        signals = frame.data_signals
        inside = [_clamped(v, s) for v, s in zip(values, signals, strict=True)]
        named = dict(zip(codec.names, inside, strict=True))
        counter = protector.counter
        unprotected = _cantools_signals(db, frame.name, named, counter=counter)
        crc = cantools.autosar.compute_profile2_crc(unprotected, frame.e2e.data_id_list[counter])
        assert crc is not None
        assert payload == _cantools_signals(db, frame.name, named, crc=crc, counter=counter)
        clamped = sum(not s.minimum <= v <= s.maximum for v, s in zip(values, signals, strict=True))
        assert (counts.sent, counts.clamped - before) == (sent, clamped)


def test_the_sender_takes_a_protector_exactly_for_protected_frames(bus: BusSpec) -> None:
    with pytest.raises(ValueError, match="a protector exactly when"):
        FrameCodec(bus.frame("MotorSetpointsLeft")).sender(None, SendCounts())


def test_codecs_cover_every_frame(bus: BusSpec) -> None:
    table = codecs(bus)
    assert set(table) == {f.name for f in bus.frames}
    assert table["SupervisorMode"].names == ("Forced", "Mode", "ActiveClutch", "ClutchState", "Fault")


CLUTCH = ("LockC1", "LockC2", "Enable", "ErrorReset", "NormalForceC1", "NormalForceC2")  # ClutchSetpoints' data


def test_the_transmitter_sends_values_given_in_any_order_of_the_signal_names(bus: BusSpec) -> None:
    """``Transmitter.sender`` takes a tuple in the caller's signal order: the frame ``payload`` builds by name."""
    frame = bus.frame("ClutchSetpoints")
    signals = {"LockC1": 1.0, "LockC2": 0.0, "Enable": 1.0, "ErrorReset": 0.0, "NormalForceC1": 1500.0,
               "NormalForceC2": 9000.0}  # fmt: skip
    names = tuple(reversed(signals))  # not the DBC order
    by_name, by_tuple = Transmitter(bus, [frame.sender]), Transmitter(bus, [frame.sender])
    send = by_tuple.sender(frame.name, names)
    for _ in range(3):  # the E2E counter advances alike
        assert send(tuple(signals[n] for n in names)) == by_name.payload(frame.name, signals)
    assert by_tuple.clamped == by_name.clamped == 3  # 9000 N clamped to the signal's maximum, counted alike


@pytest.mark.parametrize(
    ("names", "wrong"),
    [
        ((*CLUTCH[:5],), "missing NormalForceC2"),
        ((*CLUTCH, "Mode"), "not in the frame Mode"),
        (("LockC1", *CLUTCH[:1], *CLUTCH[2:]), "missing LockC2; repeated LockC1"),
    ],
)
def test_the_transmitter_refuses_signal_names_that_are_not_the_frames(
    bus: BusSpec, names: tuple[str, ...], wrong: str
) -> None:
    tx = Transmitter(bus, [bus.frame("ClutchSetpoints").sender])
    with pytest.raises(DbcError, match=f"ClutchSetpoints has the data signals LockC1, .*: {wrong}$"):
        tx.sender("ClutchSetpoints", names)
