"""Allocator benchmark: µs per allocation, p50 and p99, in each mode.

Each call allocates a request drawn from a fixed pseudo-random set (T_Σ* up to 1.2·(1 + λ)T_0,
ΔT_w* of either sign, motor speeds across the whole envelope) at the shipped Table 3 axle. Also
timed: the TV controller step, the traction-control step, the TvStatus boundaries (eqs. 23, 30)
and the whole per-AxleState domain work of the allocator node (controller + traction control +
allocation + boundaries + clutch command), and the node itself in an embedded graph: one
``AllocatorNode.on_step`` (the compiled control step, the messages built and published; a
ModeState every tenth step, as the supervisor's 100 Hz) and the same with its exact-time
synchronizer (the step's three input messages published into the graph and delivered, each a new
stamp), on a Scenario II-like operating point in Mode 2A.
Printed as ``figure <name> <value> <unit>`` lines (``make bench``). Goal: allocator p99 < 50 µs.
"""

from __future__ import annotations

import itertools
import random
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import ClassVar

from eaxle_model.kinematics import unit_speeds
from eaxle_model.modes import Clutch, Mode
from eaxle_params import paramfile
from eaxle_params.schema import build
from eaxle_runtime.graph import Graph
from eaxle_runtime.host import Host
from eaxle_runtime.interface import AXLE_STATE, DRIVER_INPUT, MODE, VEHICLE_STATE
from eaxle_runtime.messages import AxleState, DriverInput, Header, ModeState, Time, VehicleState
from eaxle_tv.allocation import Allocator
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.clutchcmd import ClutchCommander, LeadState
from eaxle_tv.step import AllocatorConfig
from eaxle_tv.traction import TractionControl, TractionState
from eaxle_tv.yawcontrol import TvState, YawController

CALLS = 50_000
WARMUP = 2_000
#: One drawn request: T_Σ*, ΔT_w*, the clutch, ω_mL, ω_mR, its slip, Δω_c1, Δω_c2.
Case = tuple[float, float, Clutch, float, float, float, float, float]


def percentiles(samples_ns: list[int]) -> tuple[float, float]:
    """(p50, p99) in µs."""
    q = statistics.quantiles(samples_ns, n=100, method="inclusive")
    return q[49] / 1e3, q[98] / 1e3


def timed(call: Callable[[int], object], n: int) -> list[int]:
    """ns of each of ``n`` calls ``call(i)`` after a warm-up."""
    for i in range(WARMUP):
        call(i)
    clock = time.perf_counter_ns
    out = []
    for i in range(n):
        t0 = clock()
        call(i)
        out.append(clock() - t0)
    return out


def main() -> None:
    values = paramfile.for_node("allocator", AllocatorNode.DEFAULTS)
    p = build(AllocatorConfig, values.values, values.sources)
    r = p.axle.ratios
    allocator = Allocator(p.axle, p.allocation)
    controller = YawController(p.vehicle, p.reference, p.yaw_control)
    commander = ClutchCommander(p.axle.clutch, p.clutch_command)
    rng = random.Random(5)
    t_0 = p.axle.t0
    cases: list[Case] = []
    for _ in range(1024):
        w_l = rng.uniform(0.0, p.axle.motor.speed_max)
        w_r = w_l * rng.uniform(0.8, 1.25)
        d_l, o_l = unit_speeds(r, w_l)
        d_r, o_r = unit_speeds(r, w_r)
        t_sum = rng.uniform(0.0, 1.2 * (1.0 + r.lam) * t_0)
        delta_tw = rng.uniform(-1.5 * t_0, 1.5 * t_0)
        clutch = rng.choice([Clutch.C1, Clutch.C2])
        slip = d_l - o_r if clutch == Clutch.C1 else d_r - o_l
        cases.append((t_sum, delta_tw, clutch, w_l, w_r, slip, d_l - o_r, d_r - o_l))
    worst = 0.0
    for mode, label in ((Mode.MODE_1, "mode1"), (Mode.MODE_2A, "mode2a"), (Mode.MODE_2B, "mode2b")):

        def allocate(i: int, mode: Mode = mode) -> object:
            t_sum, delta_tw, clutch, w_l, w_r, slip, _, _ = cases[i & 1023]
            return allocator.allocate(t_sum, delta_tw, mode, clutch, w_l, w_r, slip)

        p50, p99 = percentiles(timed(allocate, CALLS))
        worst = max(worst, p99)
        print(f"figure allocator_{label}_p50_us {p50:.2f} us")
        print(f"figure allocator_{label}_p99_us {p99:.2f} us")
    print(f"figure allocator_p99_us {worst:.2f} us")

    def bounds(i: int) -> object:
        t_sum, delta_tw, _, w_l, w_r, _, _, _ = cases[i & 1023]
        return allocator.feasible_delta_tw(t_sum, delta_tw, w_l, w_r)

    p50, p99 = percentiles(timed(bounds, CALLS))
    print(f"figure allocator_boundaries_p99_us {p99:.2f} us")

    state = TvState()

    def control(i: int) -> object:
        return controller.step(state, 0.05, 20.0, 0.3, 1e-3)

    p50, p99 = percentiles(timed(control, CALLS))
    print(f"figure tv_controller_p50_us {p50:.2f} us")
    print(f"figure tv_controller_p99_us {p99:.2f} us")

    traction = TractionControl(p.vehicle, p.traction)
    slipping = TractionState()  # a wheel past its slip limit: the limiter's whole path
    for _ in range(50):
        slipping, _ = traction.step(slipping, 5.0, 0.0, 0.0, (30.0, 22.0), (300.0, 0.0), (300.0, 0.0), 1e-3)

    def traction_step(i: int) -> object:
        return traction.step(slipping, 5.0, 0.0, 0.0, (30.0, 22.0), (300.0, 0.0), (300.0, 0.0), 1e-3)

    p50, p99 = percentiles(timed(traction_step, CALLS))
    print(f"figure traction_control_p99_us {p99:.2f} us")

    lead = LeadState()

    def node_step(i: int) -> object:
        t_sum, _, clutch, w_l, w_r, slip, slip1, slip2 = cases[i & 1023]
        _, tv = controller.step(state, 0.05, 20.0, 0.3, 1e-3)
        _, tc = traction.step(slipping, 5.0, 0.0, 0.0, (30.0, 22.0), (300.0, 0.0), (300.0, 0.0), 1e-3)
        a = allocator.allocate(t_sum, tv.delta_tw_request, Mode.MODE_2A, clutch, w_l, w_r, slip, traction=tc.limits)
        allocator.feasible_delta_tw(t_sum, tv.delta_tw_request, w_l, w_r)
        return commander.step(lead, Mode.MODE_2A, clutch, a.t_c1, a.t_c2, slip1, slip2, 1e-3)

    p50, p99 = percentiles(timed(node_step, CALLS))
    print(f"figure allocator_node_domain_p50_us {p50:.2f} us")
    print(f"figure allocator_node_domain_p99_us {p99:.2f} us")


    node_figures(cases)


class Inputs:
    """The allocator's input publishers (the plant's and the supervisor's topics)."""

    NAME: ClassVar[str] = "inputs"
    DEFAULTS: ClassVar[tuple[Path, ...]] = ()

    def __init__(self, host: Host) -> None:
        self.mode, self.vehicle = MODE.advertise(host), VEHICLE_STATE.advertise(host)
        self.driver, self.axle = DRIVER_INPUT.advertise(host), AXLE_STATE.advertise(host)

    def close(self) -> None:
        """Nothing held."""


def stamped(t_ns: int) -> Header:
    return Header(stamp=Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000))


def node_figures(cases: list[Case]) -> None:
    """µs per step of the allocator node: ``on_step`` alone, and with its synchronizer through the graph."""
    n = WARMUP + CALLS
    mode = [ModeState(header=stamped(k * 10_000_000), mode=int(Mode.MODE_2A), active_clutch=int(Clutch.C1))
            for k in range(n // 10 + 1)]  # fmt: skip

    def inputs(k: int) -> tuple[AxleState, VehicleState, DriverInput]:
        t_sum, _, _, w_l, w_r, _, slip1, slip2 = cases[k & 1023]
        header = stamped((k + 1) * 1_000_000)
        v_x = 22.2
        axle = AxleState(
            header=header, motor_speed_left=w_l, motor_speed_right=w_r, clutch_slip_speed_c1=slip1,
            clutch_slip_speed_c2=slip2, wheel_speed_left=v_x / 0.225, wheel_speed_right=v_x / 0.225 * 1.02,
            shaft_torque_left=0.5 * t_sum, shaft_torque_right=0.5 * t_sum, clutch_normal_force_c1=3000.0,
        )  # fmt: skip
        vehicle = VehicleState(header=header, vx=v_x, yaw_rate=0.6, ax=0.1)
        return axle, vehicle, DriverInput(header=header, steer_angle=0.087, torque_request=t_sum)

    steps = [inputs(k) for k in range(n)]
    with Graph() as graph:
        node = graph.add(AllocatorNode)
        count = itertools.count()  # the warm-up's steps, then the timed ones: the stamps keep rising

        def on_step(_: int) -> None:
            i = next(count)
            if i % 10 == 0:
                node.on_mode(mode[i // 10])
            node.on_step(*steps[i])

        p50, p99 = percentiles(timed(on_step, CALLS))
    print(f"figure allocator_node_on_step_p50_us {p50:.2f} us")
    print(f"figure allocator_node_on_step_p99_us {p99:.2f} us")
    with Graph() as graph:
        plant = graph.add(Inputs)
        graph.add(AllocatorNode)
        count = itertools.count()

        def synchronized(_: int) -> None:
            i = next(count)
            if i % 10 == 0:
                plant.mode.publish(mode[i // 10])
            axle, vehicle, driver = steps[i]
            plant.vehicle.publish(vehicle)  # the plant's order: the AxleState last
            plant.driver.publish(driver)
            plant.axle.publish(axle)

        p50, p99 = percentiles(timed(synchronized, CALLS))
    print(f"figure allocator_node_synchronized_p50_us {p50:.2f} us")
    print(f"figure allocator_node_synchronized_p99_us {p99:.2f} us")


if __name__ == "__main__":
    main()
