"""Message classes from src/eaxle_msgs: CDR round trips, stable type hashes, clear definition errors."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eaxle_model.modes import Clutch, ClutchState, Fault, Mode
from eaxle_runtime import messages
from eaxle_runtime.backend import EMBEDDED
from eaxle_runtime.messages import CLASSES, Frame, Header, ModeState, SetMode, SetMode_Request
from eaxle_runtime.msgdefs import MsgDefinitionError, parse_package
from eaxle_runtime.msggen import generate
from eaxle_runtime.msgs import build_typestore, interface_dir, message_types

from .strategies import draw_message

TYPES = message_types()
OWN = sorted(TYPES.own_types())
HASHES = Path(__file__).with_name("type_hashes.json")


@pytest.mark.parametrize("typename", [*OWN, "can_msgs/msg/Frame"])
@settings(max_examples=30)
@given(data=st.data())
def test_cdr_round_trip(typename: str, data: st.DataObject) -> None:
    msg = draw_message(data, TYPES, typename)
    raw = TYPES.store.serialize_cdr(msg, typename)
    back = TYPES.store.deserialize_cdr(raw, typename)
    assert same(msg, back)


def same(a: Any, b: Any) -> bool:
    """Field-by-field equality of two messages, whatever classes built them (typed, rosbags)."""
    if dataclasses.is_dataclass(a):
        return all(same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, np.ndarray):
        return bool(np.array_equal(a, b))
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)


def test_every_interface_is_generated() -> None:
    expected = {
        "eaxle_msgs/msg/" + n
        for n in ("DriverInput", "VehicleState", "AxleState", "AxleCommand", "ModeState", "TvStatus")
    } | {"eaxle_msgs/srv/SetMode_Request", "eaxle_msgs/srv/SetMode_Response"}
    assert set(OWN) == expected
    assert TYPES.fields("eaxle_msgs/srv/SetMode_Request") == ["mode", "clutch"]
    assert TYPES.fields("eaxle_msgs/srv/SetMode_Response") == ["accepted", "reason"]
    for t in ("diagnostic_msgs/msg/DiagnosticArray", "rosgraph_msgs/msg/Clock", "can_msgs/msg/Frame"):
        assert CLASSES[t].__msgtype__ == t


def test_design_contract_fields() -> None:
    """The fields the analysis, the CAN bridge and the supervisor rely on exist."""
    wheels = [
        f"{q}_{w}"
        for q in ("normal_load", "slip_ratio", "slip_angle", "fx", "fy", "mu")
        for w in ("fl", "fr", "rl", "rr")
    ]
    sides: tuple[str, ...] = ("motor_speed", "motor_torque", "motor_torque_limit", "split_ring_speed", "output_speed")
    sides += ("wheel_speed", "wheel_torque", "shaft_torque")
    clutches = ("clutch_torque", "clutch_slip_speed", "clutch_normal_force")
    need = {
        "DriverInput": ["header", "steer_angle", "torque_request", "target_speed", "park_request"],
        "VehicleState": ["header", "x", "y", "yaw", "vx", "vy", "yaw_rate", "ax", "ay", *wheels],
        "AxleState": [
            "header", "mode", "clutch_slip_power", "clutch_energy",
            *[f"{q}_{s}" for q in sides for s in ("left", "right")],
            *[f"{q}_{c}" for q in clutches for c in ("c1", "c2")],
        ],
        "AxleCommand": ["header", "mode", "motor_torque_left", "motor_torque_right", "clutch_normal_force_c1",
                        "clutch_normal_force_c2", "clutch_lock_c1", "clutch_lock_c2", "t_sum_request",
                        "delta_tw_request"],
        "ModeState": ["header", "mode", "active_clutch", "clutch_state", "reason", "fault"],
        "TvStatus": ["header", "yaw_rate_ref", "yaw_rate_error", "delta_tw_request", "delta_tw_max_mode1",
                     "delta_tw_max_mode2a", "t_sum", "saturated", "solve_time"],
    }  # fmt: skip
    for name, fields in need.items():
        missing = set(fields) - set(TYPES.fields(f"eaxle_msgs/msg/{name}"))
        assert not missing, (name, missing)


def test_codes_match_the_domain_enums() -> None:
    """eaxle_model's enums carry the same codes as ModeState's constants (the wire definition)."""
    consts = TYPES.constants("eaxle_msgs/msg/ModeState")
    for enum, prefix in ((Mode, "MODE_"), (Clutch, "CLUTCH_"), (ClutchState, "STATE_"), (Fault, "FAULT_")):
        wire = {k: v for k, v in consts.items() if k.startswith(prefix)}
        ours = {(e.name if e.name.startswith(prefix) else prefix + e.name): e.value for e in enum}
        assert wire == ours, prefix


def test_hashes_are_stable() -> None:
    """The RIHS01 hashes equal the committed table: a changed field changes the wire type.

    After an intended message change, regenerate with
    ``python -m eaxle_runtime.msgs > src/eaxle_runtime/test/type_hashes.json``.
    """
    current = {t: TYPES.hash(t) for t in OWN}
    assert current == json.loads(HASHES.read_text())
    assert TYPES.hash("std_msgs/msg/Header") == (
        "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"
    )


def copy_package(tmp_path: Path) -> Path:
    root = tmp_path / "eaxle_msgs"
    for sub in ("msg", "srv"):
        (root / sub).mkdir(parents=True)
        for f in (interface_dir() / sub).iterdir():
            (root / sub / f.name).write_text(f.read_text())
    return root


def test_comments_do_not_change_hashes_but_fields_do(tmp_path: Path) -> None:
    root = copy_package(tmp_path)
    path = root / "msg" / "TvStatus.msg"
    path.write_text("# another comment\n" + path.read_text().replace("# yaw", "# the yaw"))
    assert build_typestore(root).hash_rihs01("eaxle_msgs/msg/TvStatus") == TYPES.hash("eaxle_msgs/msg/TvStatus")
    path.write_text(path.read_text().replace("float64 t_sum ", "float64 t_total "))
    assert build_typestore(root).hash_rihs01("eaxle_msgs/msg/TvStatus") != TYPES.hash("eaxle_msgs/msg/TvStatus")


@pytest.mark.parametrize(
    ("text", "line", "fragment"),
    [
        ("float64 a\nflaot64 b\n", 2, "unknown type 'flaot64'"),
        ("float64 a\nfloat64 b c\n", 2, "unexpected 'c' after field 'b'"),
        ("# c\n\nfloat64 Bad\n", 3, "must be lower_snake_case"),
        ("uint8 A=300\n", 1, "A = 300 does not fit uint8"),
        ("uint8 lower=1\n", 1, "must be UPPER_CASE"),
        ("float64\n", 1, "needs a type and a name"),
        ("float64 a\nfloat64 a\n", 2, "defined twice"),
        ("float64[x] a\n", 1, "malformed type"),
    ],
)
def test_malformed_msg_names_file_and_line(tmp_path: Path, text: str, line: int, fragment: str) -> None:
    root = copy_package(tmp_path)
    bad = root / "msg" / "Bad.msg"
    bad.write_text(text)
    with pytest.raises(MsgDefinitionError, match=fragment) as err:
        parse_package(root, "eaxle_msgs", TYPES.store.fielddefs.keys())
    assert f"{bad}:{line}:" in str(err.value)


def test_malformed_srv_response_line(tmp_path: Path) -> None:
    root = copy_package(tmp_path)
    srv = root / "srv" / "SetMode.srv"
    lines = srv.read_text().splitlines()
    lines.append("bool bad name")
    srv.write_text("\n".join(lines) + "\n")
    with pytest.raises(MsgDefinitionError, match=rf"SetMode.srv:{len(lines)}: unexpected 'name'"):
        parse_package(root, "eaxle_msgs", TYPES.store.fielddefs.keys())


def test_generated_module_is_up_to_date() -> None:
    """messages.py is exactly what the .msg/.srv files generate (python -m eaxle_runtime.msggen rewrites it)."""
    assert generate(build_typestore(), interface_dir()) == Path(messages.__file__).read_text(encoding="utf-8")


@pytest.mark.parametrize("typename", [t for t in CLASSES if "/srv/" not in t or t.endswith(("_Request", "_Response"))])
def test_typed_classes_have_the_definitions_fields_and_constants(typename: str) -> None:
    cls = CLASSES[typename]
    assert cls.__msgtype__ == typename
    assert [f.name for f in dataclasses.fields(cls)] == TYPES.fields(typename)
    assert {name: getattr(cls, name) for name in TYPES.constants(typename)} == TYPES.constants(typename)
    assert not hasattr(cls(), "__dict__")  # slotted: a misspelt attribute cannot be set


def test_typed_classes_take_keywords_with_ros_defaults() -> None:
    m = ModeState(mode=ModeState.MODE_2A, reason="tv")
    assert (m.mode, m.reason, m.fault, m.forced, m.time_in_mode) == (2, "tv", 0, False, 0.0)
    assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id) == (0, 0, "")
    frame = Frame(id=0x183)
    assert isinstance(frame.data, np.ndarray)  # the default: zeros, as rosbags' and rosidl's
    assert frame.data.tolist() == [0] * 8 and frame.data.dtype == np.uint8
    assert Frame().data is not frame.data  # every message its own array
    with pytest.raises(TypeError, match="moed"):
        ModeState(moed=2)  # type: ignore[call-arg]
    with pytest.raises(TypeError):
        ModeState(Header(), 2)  # type: ignore[call-arg]  # keywords only
    assert SetMode.Request is SetMode_Request and SetMode.__srvtype__ == "eaxle_msgs/srv/SetMode"


def test_header_stamp_and_bytes() -> None:
    h = EMBEDDED.header(12_345_678_901)
    assert (h.stamp.sec, h.stamp.nanosec, h.frame_id) == (12, 345_678_901, "")
    assert EMBEDDED.header(12_345_678_901) is h  # one header per instant
    assert EMBEDDED.header(1).stamp.nanosec == 1
    assert EMBEDDED.byte(2) == 2 and EMBEDDED.byte_value(2) == 2 and EMBEDDED.byte_value(b"\x02") == 2
