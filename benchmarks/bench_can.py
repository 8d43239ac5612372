"""CAN benchmark: the bridge node per simulated millisecond, one codec cycle, sustained frame rates.

``can_bridge_us_per_sim_ms`` is what the bridge node adds to the embedded graph per simulated
millisecond, as in ``eaxle run`` without recording (no bus, no subscriber on /eaxle/can/tx, so no
can_msgs/Frame mirror) with a 1 kHz AxleCommand and a 100 Hz ModeState: the process CPU time of the
graph with the bridge minus without it, per simulated ms (the graph's dispatch of the bridge's
timers and messages included), best of several runs; ``can_bridge_mirrored_us_per_sim_ms`` the
same with every frame mirrored, as in a recorded run. A 1 ms cycle of the codec builds two motor
setpoint frames and the clutch setpoint frame from an axle setpoint (saturation, encoding and AUTOSAR E2E Profile 2
included); the cantools figure is the same cycle with cantools' strict encoder and its profile 2
CRC, for comparison. Per frame: ``can_tx_frame_cpu`` one motor setpoint frame from its values
(``Transmitter.sender``, the ECUs' and tests' path), ``can_tx_timer_frame_cpu`` and
``can_tx_timer_skip_frame_cpu`` a motor setpoint frame in the bridge's compiled send timer
(``eaxle_can.sendplan``: a 1 ms call, both motor setpoint frames from a fresh AxleCommand, per
frame), built and protected (sent to a bus that drops them: no can_msgs/Frame) or only counted (no
bus, no subscriber). Printed as ``figure <name> <value> <unit>`` lines.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import ClassVar

import can
import cantools.autosar

from eaxle_can.bridge_node import BridgeNode
from eaxle_can.bus import message
from eaxle_can.dbc import BRIDGE_NODE, BusSpec, load_bus, load_database
from eaxle_can.emulator import EMULATED_NODES
from eaxle_can.receiver import Receiver
from eaxle_can.replay import read_frames, replay
from eaxle_can.sendplan import Outputs, compile_slot, plan
from eaxle_can.setpoints import (
    CLUTCH_SETPOINTS,
    MOTOR_SETPOINTS,
    MOTOR_SIGNALS,
    AxleSetpoint,
    ModeBroadcast,
    motor_values,
    setpoint_signals,
)
from eaxle_can.transmitter import Transmitter
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_CMD, CAN_TX, MODE
from eaxle_runtime.messages import AxleCommand, ModeState
from eaxle_runtime.recorder import Recorder

CYCLES = 20_000
FRAMES = 50_000
SETPOINT = AxleSetpoint(12.345, 7.5, 2500.0, 0.0, False, False, True)
REPLAY_RUN = 10.0  # s
CYCLE_FRAMES = (MOTOR_SETPOINTS["left"], MOTOR_SETPOINTS["right"], CLUTCH_SETPOINTS)


def cpu_us(work: Callable[[], object], n: int) -> float:
    """CPU time per call of ``work``, µs (process time: what the bridge's core spends)."""
    work()
    start = time.process_time_ns()
    for _ in range(n):
        work()
    return (time.process_time_ns() - start) / n / 1e3


def figure(name: str, value: float, unit: str) -> None:
    print(f"figure {name} {value:.{2 if value < 10 else 1 if value < 1000 else 0}f} {unit}")


def graph_cpu_us_per_ms(with_bridge: bool, mirrored: bool = False, seconds: float = 3.0) -> float:
    """Process CPU time of the embedded graph per simulated ms: the Ramp, and the bridge if asked.

    ``mirrored``: /eaxle/can/tx has a sink that takes every frame (what a recorder is), so the
    bridge builds its can_msgs/Frame mirror; without one it sends to the bus only.
    """
    with Graph(overrides={"bridge.interface": "none"}) as g:
        g.add(Ramp)
        if with_bridge:
            g.add(BridgeNode)
            if mirrored:
                g.topics[CAN_TX.name].add_sink(lambda t_ns, msg: None)
        start = time.process_time_ns()
        result = g.run(until=seconds)
        return (time.process_time_ns() - start) / 1e3 / (result.t_end * 1e3)


def main() -> None:
    bridge = min(graph_cpu_us_per_ms(True) - graph_cpu_us_per_ms(False) for _ in range(5))
    figure("can_bridge_us_per_sim_ms", bridge, "us")
    mirrored = min(graph_cpu_us_per_ms(True, mirrored=True) - graph_cpu_us_per_ms(False) for _ in range(5))
    figure("can_bridge_mirrored_us_per_sim_ms", mirrored, "us")
    bus = load_bus()
    db = load_database()
    tx = Transmitter(bus, [BRIDGE_NODE])

    def cycle() -> None:
        signals = setpoint_signals(SETPOINT, 21.0)
        for name in CYCLE_FRAMES:
            tx.payload(name, signals[name])

    messages = {name: db.get_message_by_name(name) for name in CYCLE_FRAMES}
    counters = dict.fromkeys(CYCLE_FRAMES, 0)
    data_ids = {name: bus.frame(name).e2e.data_id_list for name in CYCLE_FRAMES}  # type: ignore[union-attr]

    def cycle_cantools() -> None:
        signals = setpoint_signals(SETPOINT, 21.0)
        for name in CYCLE_FRAMES:
            counters[name] = (counters[name] + 1) % 16
            payload = messages[name].encode({**signals[name], "Crc": 0, "Counter": counters[name]}, strict=True)
            cantools.autosar.apply_profile2_crc(payload, data_ids[name][counters[name]])

    figure("can_tx_cycle_cpu", cpu_us(cycle, CYCLES), "us")
    figure("can_tx_cycle_cpu_cantools", cpu_us(cycle_cantools, CYCLES // 10), "us")
    send_frame(bus)

    # receive side: check (E2E, DLC, range) and decode one feedback frame
    ecus = Transmitter(bus, EMULATED_NODES)
    name = "MotorActual1Left"
    fid = bus.frame(name).frame_id
    fb = {
        "SystemReady": 1, "Error": 0, "Warn": 0, "Derating": 0, "QuitDcOn": 1, "DcOn": 1, "QuitInverterOn": 1,
        "InverterOn": 1, "ActualSpeed": 4775.0, "ActualTorque": 10.0, "TorqueLimit": 21.0,
    }  # fmt: skip
    stream = [bytes(ecus.payload(name, fb)) for _ in range(FRAMES)]
    rx = Receiver(bus, [BRIDGE_NODE])
    it = iter(stream)
    figure("can_rx_frame_cpu", cpu_us(lambda: rx.receive(fid, next(it), 0) and None, FRAMES - 1), "us")

    # sustained: build, protect, check and decode frames back to back
    tx2, rx2 = Transmitter(bus, EMULATED_NODES), Receiver(bus, [BRIDGE_NODE])
    start = time.perf_counter()
    for _ in range(FRAMES):
        rx2.receive(fid, tx2.payload(name, fb), 0)
    figure("can_frames_per_s_codec", FRAMES / (time.perf_counter() - start), "frames/s")

    # sustained through python-can's virtual bus (one process: send, recv, check, decode)
    a = can.Bus(interface="virtual", channel="bench_can")
    b = can.Bus(interface="virtual", channel="bench_can")
    tx3, rx3 = Transmitter(bus, EMULATED_NODES), Receiver(bus, [BRIDGE_NODE])
    try:
        start = time.perf_counter()
        taken = 0
        for _ in range(FRAMES // 5):
            a.send(message(fid, tx3.payload(name, fb)))
            msg = b.recv(timeout=1.0)
            assert msg is not None
            taken += rx3.receive(msg.arbitration_id, bytes(msg.data), 0) is not None
        elapsed = time.perf_counter() - start
    finally:
        a.shutdown()
        b.shutdown()
    assert taken == FRAMES // 5
    figure("can_frames_per_s_virtual_bus", taken / elapsed, "frames/s")
    replay_timing()


def send_frame(bus: BusSpec) -> None:
    """One motor setpoint frame: by the per-frame sender, and in the bridge's compiled send timer (built, skipped)."""
    tx = Transmitter(bus, [BRIDGE_NODE])
    send = tx.sender(MOTOR_SETPOINTS["left"], MOTOR_SIGNALS)
    values = motor_values(SETPOINT.motor_torque_left, 21.0, True)
    figure("can_tx_frame_cpu", cpu_us(lambda: send(values), CYCLES * 5), "us")
    with Graph(overrides={"bridge.interface": "none"}) as g:
        builders = g.add(BridgeNode).builders()
    frames = [plan(bus.frame(MOTOR_SETPOINTS[side]), builders[MOTOR_SETPOINTS[side]]) for side in ("left", "right")]
    dropped = Outputs(lambda frame_id, data: None, print, print, None)  # a bus that drops them, never mirrored
    slot = compile_slot(tx, frames, dropped)
    command = AxleCommand(motor_torque_left=SETPOINT.motor_torque_left, motor_torque_right=SETPOINT.motor_torque_right)
    mode = ModeBroadcast()
    bus_call = slot.bus
    assert bus_call is not None
    figure("can_tx_timer_frame_cpu", cpu_us(lambda: bus_call(command, mode), CYCLES * 5) / 2, "us")
    figure("can_tx_timer_skip_frame_cpu", cpu_us(lambda: slot.skip(command, mode), CYCLES * 5) / 2, "us")


class Ramp:
    """A torque ramp on /eaxle/axle_cmd every 1 ms and the mode at 100 Hz (the allocator and supervisor)."""

    NAME: ClassVar[str] = "ramp"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.host = host
        self.pub = AXLE_CMD.advertise(host)
        self.pub_mode = MODE.advertise(host)
        self.mode = self.pub_mode.msg_type(mode=ModeState.MODE_2A, active_clutch=1)
        host.create_timer(0.001, self.tick)
        host.create_timer(0.01, lambda: self.pub_mode.publish(self.mode))

    def tick(self) -> None:
        torque = (self.host.now_ns() // 1_000_000 % 2000) / 100.0
        self.pub.publish(self.pub.msg_type(motor_torque_left=torque, motor_torque_right=torque))

    def close(self) -> None:
        pass


def replay_timing() -> None:
    """Replay a recorded 10 s bridge run onto python-can's virtual bus; timing error vs. the recording."""
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / "run"
        with Graph(overrides={"bridge.interface": "none"}) as g:
            Recorder(bag, g.types).attach(g)
            g.add(Ramp)
            g.add(BridgeNode)
            g.run(until=REPLAY_RUN)
        out = can.Bus(interface="virtual", channel="bench_can_replay")
        try:
            summary = replay(out, read_frames(bag).messages)
        finally:
            out.shutdown()
    figure("can_replay_frames_per_s", summary.frames / summary.duration, "frames/s")
    figure("can_replay_timing_p50", summary.percentile(0.5) * 1e3, "ms")
    figure("can_replay_timing_p99", summary.percentile(0.99) * 1e3, "ms")


if __name__ == "__main__":
    main()
