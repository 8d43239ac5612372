"""The bridge node in the embedded lockstep graph, against the ECU emulator node on a virtual bus."""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar, cast

import can
import numpy as np
import pytest

from eaxle_can import bridge_node
from eaxle_can.bridge_node import BridgeNode
from eaxle_can.bus import message
from eaxle_can.codec import FrameCodec
from eaxle_can.dbc import BRIDGE_NODE, BusSpec, DbcError
from eaxle_can.ecu_node import EcuNode
from eaxle_can.health import BUS, frame_name
from eaxle_runtime.backend import MessageBackend, RosidlBackend
from eaxle_runtime.cdr import compile_serializer
from eaxle_runtime.diagnostics import ERROR, OK, STALE, WARN
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_CMD, AXLE_STATE, CAN_FEEDBACK, CAN_RX, CAN_TX, DIAGNOSTICS, ECU_AXLE_CMD
from eaxle_runtime.messages import AxleState, DiagnosticArray, Frame, Header, Time
from eaxle_runtime.msgs import message_types

CHANNELS = itertools.count()


class Commander:
    """Publishes one AxleCommand every 1 ms until ``STOP`` s (a stand-in for the allocator)."""

    NAME: ClassVar[str] = "commander"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()
    STOP: ClassVar[float] = math.inf

    def __init__(self, host: Host) -> None:
        self.host = host
        self.pub = AXLE_CMD.advertise(host)
        host.create_timer(0.001, self.tick)

    def tick(self) -> None:
        if self.host.now_ns() >= self.STOP * 1e9:
            return
        self.pub.publish(
            self.pub.msg_type(
                header=self.host.types.header(self.host.now_ns()),
                mode=2,
                motor_torque_left=10.0,
                motor_torque_right=12.5,
                clutch_normal_force_c1=2000.0,
                clutch_lock_c2=True,
            )
        )

    def close(self) -> None:
        pass


class StoppingCommander(Commander):
    STOP = 0.1


class OutOfRangeCommander(Commander):
    """Commands outside the signals' ranges (clamped and counted by the bridge), varying every 1 ms."""

    def tick(self) -> None:
        n = self.host.now_ns() // 1_000_000
        self.pub.publish(
            self.pub.msg_type(
                header=self.host.types.header(self.host.now_ns()),
                motor_torque_left=30.0 if n % 3 == 0 else n % 17 * 0.0625,
                motor_torque_right=math.nan if n % 5 == 0 else -(n % 11) * 0.125,
                clutch_normal_force_c1=9000.0 if n % 7 == 0 else 100.0 * (n % 13),
                clutch_lock_c1=n % 2 == 0,
            )
        )


@pytest.fixture
def channel() -> str:
    """A virtual-bus channel of this test alone."""
    return f"eaxle-test-{next(CHANNELS)}"


@pytest.fixture
def make_graph(channel: str) -> Iterator[Any]:
    graphs: list[Any] = []

    def make(**overrides: Any) -> Any:
        base = {"bridge.interface": "virtual", "bridge.channel": channel, "ecu.channel": channel}
        g = Graph(overrides={**base, **overrides})
        graphs.append(g)
        return g

    yield make
    for g in graphs:
        g.close()


def statuses(array: Any) -> dict[str, Any]:
    return {s.name: s for s in array.status}


def values(status: Any) -> dict[str, str]:
    return {kv.key: kv.value for kv in status.values}


def decode(bus: BusSpec, frame: Any) -> dict[str, float]:
    spec = bus.by_id()[frame.id]
    return FrameCodec(spec).decode_map(bytes(frame.data[: frame.dlc]))


def bus_loop(make_graph: Any, commander: type[Commander] = Commander) -> Any:
    """A graph of ``commander``, the bridge and the ECU emulator on this test's virtual bus."""
    g = make_graph()
    g.add(commander)
    g.add(BridgeNode)
    g.add(EcuNode)
    return g


def test_closed_loop_through_the_bus(make_graph: Any, bus: BusSpec) -> None:
    g = bus_loop(make_graph)
    tx, rx = g.collect(CAN_TX.name), g.collect(CAN_RX.name)
    feedback = g.collect(CAN_FEEDBACK.name)
    realized = g.collect(ECU_AXLE_CMD.name)
    diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
    g.publish(
        AXLE_STATE.name,
        AxleState(
            motor_speed_left=1000.0,
            motor_speed_right=-50.0,
            motor_torque_left=10.0,
            motor_torque_right=12.5,
            motor_torque_limit_left=21.0,
            motor_torque_limit_right=20.0,
            clutch_normal_force_c1=1999.9,
            clutch_locked_c2=True,
        ),
    )
    g.run(until=0.2)
    # every VCU frame at its DBC cycle time: 200 ms / cycle each
    sent = {f.name: sum(1 for m in tx if m.id == f.frame_id) for f in bus.sent_by(BRIDGE_NODE)}
    assert sent == {f.name: round(0.2 / f.cycle_time) for f in bus.sent_by(BRIDGE_NODE)}
    last_left = decode(bus, [m for m in tx if m.id == bus.frame("MotorSetpointsLeft").frame_id][-1])
    assert last_left["TorqueCommand"] == 10.0 and last_left["Enable"] == 1.0
    # the ECUs realize the command, and answer with the plant's values
    cmd = realized[-1]
    assert (cmd.motor_torque_left, cmd.motor_torque_right, cmd.clutch_normal_force_c1) == (10.0, 12.5, 2000.0)
    assert cmd.clutch_lock_c2 is True and cmd.mode == 0  # no ModeState yet: the broadcast says SAFE
    fb = feedback[-1]
    assert fb.motor_speed_left == pytest.approx(1000.0, abs=0.06)  # 1 rpm resolution
    assert fb.motor_torque_right == 12.5 and fb.motor_torque_limit_right == 20.0
    assert fb.clutch_normal_force_c1 == 1999.875 and fb.clutch_locked_c2 is True
    assert math.isnan(fb.wheel_speed_left)  # not carried on the bus
    # the ECUs' frames are mirrored on /eaxle/can/rx; the bridge's own are not
    rx_ids = {m.id for m in rx}
    assert rx_ids == {f.frame_id for f in bus.received_by(BRIDGE_NODE)}
    last = statuses(diagnostics[-1])
    assert all(s.level == OK for s in last.values()), {n: s.message for n, s in last.items() if s.level != OK}
    assert values(last[BUS])["wrong_crc"] == "0"


def test_safe_setpoints_when_commands_stop(make_graph: Any, bus: BusSpec) -> None:
    g = bus_loop(make_graph, StoppingCommander)
    tx = g.collect(CAN_TX.name)
    realized = g.collect(ECU_AXLE_CMD.name)
    diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
    g.run(until=0.3)
    left = [(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, decode(bus, m)) for m in tx if m.id == 0x184]
    # commands stop after 0.099 s; the 20 ms command timeout passes at 0.119 s
    assert all(sig["Enable"] == 1.0 for t, sig in left if t <= 119_000_000)
    assert all(sig["Enable"] == 0.0 and sig["TorqueCommand"] == 0.0 for t, sig in left if t >= 120_000_000)
    clutch = [decode(bus, m) for m in tx if m.id == bus.frame("ClutchSetpoints").frame_id][-1]
    assert clutch["NormalForceC1"] == 0.0 and clutch["LockC2"] == 0.0
    assert realized[-1].motor_torque_left == 0.0 and realized[-1].clutch_lock_c2 is False
    assert statuses(diagnostics[-1])[BUS].level == WARN


def test_no_bus_only_mirrors(make_graph: Any, bus: BusSpec) -> None:
    g = make_graph(**{"bridge.interface": "none"})
    g.add(Commander)
    g.add(BridgeNode)
    tx, rx = g.collect(CAN_TX.name), g.collect(CAN_RX.name)
    diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
    g.run(until=0.1)
    assert len(tx) == sum(round(0.1 / f.cycle_time) for f in bus.sent_by(BRIDGE_NODE))
    for f in bus.sent_by(BRIDGE_NODE):  # each frame at multiples of its own cycle time (the DBC's)
        assert {t % round(f.cycle_time * 1e9) for t, frame_id, _ in _frames(tx) if frame_id == f.frame_id} == {0}
    assert rx == []
    assert [s.name for s in diagnostics[-1].status] == [BUS] and diagnostics[-1].status[0].level == OK


def _frames(messages: list[Any]) -> list[tuple[int, int, bytes]]:
    return [(m.header.stamp.sec * 10**9 + m.header.stamp.nanosec, m.id, bytes(m.data)) for m in messages]


def test_without_bus_or_subscriber_the_frames_run_on_unbuilt(make_graph: Any, bus: BusSpec) -> None:
    """No bus, nobody on CAN_TX: no payload is built, yet counters and counts run on as if it were."""
    runs = []
    for late in (False, True):
        g = make_graph(**{"bridge.interface": "none"})
        g.add(OutOfRangeCommander)
        g.add(BridgeNode)
        diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
        tx = [] if late else g.collect(CAN_TX.name)
        g.run(until=0.1)
        if late:
            assert g.topics[CAN_TX.name].published == 0
            tx = g.collect(CAN_TX.name)
        g.run(until=0.2)
        runs.append((_frames(tx), [values(statuses(d)[BUS]) for d in diagnostics]))
    (always, always_diagnostics), (later, later_diagnostics) = runs
    assert later == [f for f in always if f[0] > 100_000_000] and len(later) == len(always) // 2
    assert later_diagnostics == always_diagnostics
    assert int(later_diagnostics[-1]["clamped_values"]) > 100  # clamping was counted unmirrored too


def test_one_timer_sends_every_frame_whose_cycle_is_a_multiple_of_the_shortest() -> None:
    a, b, c, d = (cast(Any, (frame_id,)) for frame_id in range(4))  # entries pass through untouched
    out = bridge_node.schedules([(1_000_000, a), (10_000_000, b), (5_000_000, c), (3_500_000, d)])
    (period, schedule), *alone = out
    assert period == 1_000_000 and len(schedule) == 10
    for n in range(30):  # each frame on the calls its cycle divides, in DBC order
        assert schedule[n % 10] == tuple(e for e, every in ((a, 1), (b, 10), (c, 5)) if n % every == 0)
    assert alone == [(3_500_000, ((d,),))]


def test_missing_ecus_time_out(make_graph: Any, bus: BusSpec) -> None:
    g = make_graph()
    g.add(Commander)
    g.add(BridgeNode)
    diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
    g.run(until=0.2)
    last = statuses(diagnostics[-1])
    for f in bus.received_by(BRIDGE_NODE):
        assert last[frame_name(f.name)].level == ERROR and last[frame_name(f.name)].message == "timeout"
    assert last["eaxle_can/inverter/left"].level == STALE


def test_foreign_frames_are_mirrored_counted_and_never_feedback(make_graph: Any, channel: str, bus: BusSpec) -> None:
    g = make_graph()
    g.add(Commander)
    g.add(BridgeNode)
    rx, feedback = g.collect(CAN_RX.name), g.collect(CAN_FEEDBACK.name)
    diagnostics = g.collect(DIAGNOSTICS.name, DiagnosticArray)
    other = can.Bus(interface="virtual", channel=channel)
    try:
        other.send(message(0x7AB, b"\x01\x02"))  # unknown ID
        other.send(message(0x283, b"\x00" * 8))  # a feedback ID with a wrong CRC
        other.send(message(0x283, b"\x00" * 7))  # wrong DLC
        other.send(message(0x184, b"\x00" * 8))  # the bridge's own setpoint ID: an echo
        g.run(until=0.15)
    finally:
        other.shutdown()
    assert [m.id for m in rx] == [0x7AB, 0x283, 0x283]
    assert feedback == []
    bus_values = values(statuses(diagnostics[-1])[BUS])
    assert (bus_values["unknown_id"], bus_values["wrong_crc"], bus_values["wrong_dlc"], bus_values["echoes"]) == (
        "1",
        "1",
        "1",
        "1",
    )


def test_a_vcu_frame_without_a_builder_is_refused_at_start(make_graph: Any, tmp_path: Path) -> None:
    """A DBC whose VCU sends a frame the bridge cannot fill fails when the node starts, naming the frame."""
    text = (Path(bridge_node.__file__).parent / "dbc" / "eaxle.dbc").read_text()
    block = text[text.index("BO_ 784 SupervisorMode") : text.index("\n\n", text.index("BO_ 784 SupervisorMode"))]
    extra = block.replace("BO_ 784 SupervisorMode", "BO_ 785 VcuHeartbeat")
    own = [line for line in text.splitlines() if line.startswith("BA_ ") and " 784 " in line]
    attributes = [line.replace(" 784 ", " 785 ") for line in own]
    dbc = tmp_path / "extra.dbc"
    dbc.write_text(text.replace(block, f"{block}\n\n{extra}") + "\n".join(attributes) + "\n")
    g = make_graph(**{"bridge.dbc": str(dbc)})
    with pytest.raises(DbcError, match="VCU frame VcuHeartbeat has no builder in the bridge"):
        g.add(BridgeNode)


def test_the_mirror_is_built_only_while_can_tx_has_a_subscriber(make_graph: Any, bus: BusSpec) -> None:
    """Every frame goes on the bus; can_msgs/Frame on CAN_TX only while someone (a recorder, a node) subscribes."""
    g = bus_loop(make_graph)
    realized = g.collect(ECU_AXLE_CMD.name)
    g.run(until=0.1)
    assert g.topics[CAN_TX.name].published == 0
    assert (realized[-1].motor_torque_left, realized[-1].clutch_normal_force_c1) == (10.0, 2000.0)  # sent all along
    tx = g.collect(CAN_TX.name)
    g.run(until=0.2)
    assert len(tx) == sum(round(0.1 / f.cycle_time) for f in bus.sent_by(BRIDGE_NODE))
    # the E2E counters ran on while unmirrored: the first mirrored left setpoint is its 101st frame
    first_left = next(m for m in tx if m.id == bus.frame("MotorSetpointsLeft").frame_id)
    assert decode(bus, first_left)["TorqueCommand"] == 10.0
    assert first_left.data[1] & 0x0F == 101 % 16


def test_the_mirror_holds_the_payload_bytes_and_serializes_as_a_uint8_array(make_graph: Any, bus: BusSpec) -> None:
    """In the embedded graph can_msgs/Frame's data is the payload itself: the bag's bytes are a uint8 array's."""
    g = bus_loop(make_graph)
    tx, rx = g.collect(CAN_TX.name), g.collect(CAN_RX.name)
    g.run(until=0.05)
    serialize = compile_serializer(message_types().store, CAN_TX.typename)
    assert tx and rx
    for m in tx + rx:
        assert isinstance(m.data, bytes) and len(m.data) == 8
        as_array = Frame(header=m.header, id=m.id, is_rtr=m.is_rtr, is_extended=m.is_extended, is_error=m.is_error,
                         dlc=m.dlc, data=np.frombuffer(m.data, np.uint8))  # fmt: skip
        assert serialize(m) == serialize(as_array)


class _RosidlFrame:
    """can_msgs/Frame as rosidl builds it: keywords, and the data made a uint8 array of 8 (bytes are refused)."""

    __msgtype__ = "can_msgs/msg/Frame"

    def __init__(self, **fields: Any) -> None:
        data = np.array(fields.pop("data"), dtype=np.uint8)  # rosidl's constructor: ValueError for bytes
        assert data.shape == (8,)
        self.data = data
        self.__dict__.update(fields)


class _RosidlLike(RosidlBackend):
    """rosidl's construction rules (keywords; its Frame's data) without a ROS installation."""

    def __init__(self) -> None:
        MessageBackend.__init__(self)
        self._classes = {}
        self._time, self._header = Time, Header

    def of(self, cls: type[Any]) -> type[Any]:
        return _RosidlFrame if cls is Frame else cls


def test_under_rosidl_the_mirror_is_a_uint8_array(channel: str, bus: BusSpec) -> None:
    overrides = {"bridge.interface": "virtual", "bridge.channel": channel, "ecu.channel": channel}
    with Graph(overrides=overrides, backend=_RosidlLike()) as g:
        g.add(Commander)
        g.add(BridgeNode)
        g.add(EcuNode)
        tx, rx = g.collect(CAN_TX.name), g.collect(CAN_RX.name)
        g.run(until=0.05)
    assert tx and rx and all(isinstance(m, _RosidlFrame) for m in tx + rx)
    left = [m for m in tx if m.id == bus.frame("MotorSetpointsLeft").frame_id]
    assert decode(bus, left[-1])["TorqueCommand"] == 10.0
