"""The ROS 2 executable of eaxle_plant, kept small: signals are handled before the plant (numba) is imported."""

from __future__ import annotations

from eaxle_runtime.rosmain import run_node


def sim() -> int:
    """``ros2 run eaxle_plant sim``: the plant and the driver, the run's clock source (publishes ``/clock``)."""
    return run_node("eaxle_plant.sim_node:SimNode", clock_source=True)
