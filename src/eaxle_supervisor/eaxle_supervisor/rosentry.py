"""The ROS 2 executable of eaxle_supervisor, kept small: signals are handled before the node is imported."""

from __future__ import annotations

from eaxle_runtime.rosmain import run_node


def supervisor() -> int:
    """``ros2 run eaxle_supervisor supervisor``."""
    return run_node("eaxle_supervisor.supervisor_node:SupervisorNode")
