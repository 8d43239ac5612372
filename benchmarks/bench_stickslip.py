"""The stick-slip guard's cost: what a run-time check of Mode 2A's operating point pays per call.

:class:`eaxle_plant.stickslip.StickSlipBoundary` is built once (c_crit tabulated over vehicle speed from
the linear model's loop mobility) and then queried with pure arithmetic. Each figure is the fastest
of five runs (the machine is shared). Prints ``figure <name> <value> <unit>`` lines:

- ``stickslip_table_s``: building the table (40 speeds, one linear model and one crossing search each);
- ``stickslip_unstable_us``: one ``unstable(F_N, Δω, v, margin)`` call;
- ``stickslip_max_force_us``: one ``max_normal_force(Δω, v, margin)`` call;
- ``stickslip_band_us``: one ``slip_band(F_N, v, margin)`` call (the Lambert-W edges);
- ``stickguard_far_us``, ``stickguard_near_us``: the allocator's guard per Mode 2A step
  (:meth:`eaxle_tv.stickguard.StickGuard.torque_limit`), far from stick (Scenario II's 125 rad/s,
  one comparison) and near it (4 rad/s, the force limit).
"""

from __future__ import annotations

import time
from collections.abc import Callable

from eaxle_params import paramfile
from eaxle_params.schema import build as build_params
from eaxle_plant import simparams
from eaxle_plant.stickslip import boundary_table
from eaxle_tv.allocator_node import AllocatorNode
from eaxle_tv.step import AllocatorConfig
from eaxle_tv.stickguard import StickGuard

CALLS = 20000


def fastest(repeats: int, fn: Callable[[], None]) -> float:
    """Fastest wall time of ``repeats`` calls of ``fn``, s."""
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t0)
    return min(walls)


def main() -> None:
    axle, sim = simparams.load()

    def build_table() -> None:
        boundary_table(axle, sim)

    build = fastest(3, build_table)
    table = boundary_table(axle, sim)
    print(f"figure stickslip_table_s {build:.3f} s")

    def unstable() -> None:
        for k in range(CALLS):
            table.unstable(1000.0 + k % 7, -4.0, 0.8, 0.2)

    def max_force() -> None:
        for k in range(CALLS):
            table.max_normal_force(-4.0 - 1e-4 * (k % 7), 0.8, 0.2)

    def band() -> None:
        for k in range(CALLS):
            table.slip_band(1000.0 + k % 7, 0.8, 0.2)

    for name, fn in (("unstable", unstable), ("max_force", max_force), ("band", band)):
        print(f"figure stickslip_{name}_us {1e6 * fastest(5, fn) / CALLS:.2f} us")

    values = paramfile.for_node("allocator", AllocatorNode.DEFAULTS)
    p = build_params(AllocatorConfig, values.values, values.sources)
    guard = StickGuard(p.axle, p.stick_guard)

    def far() -> None:
        for k in range(CALLS):
            guard.torque_limit(-125.0 - 1e-4 * (k % 7), 22.2)

    def near() -> None:
        for k in range(CALLS):
            guard.torque_limit(-4.0 - 1e-4 * (k % 7), 3.5)

    for name, fn in (("far", far), ("near", near)):
        print(f"figure stickguard_{name}_us {1e6 * fastest(5, fn) / CALLS:.2f} us")


if __name__ == "__main__":
    main()
