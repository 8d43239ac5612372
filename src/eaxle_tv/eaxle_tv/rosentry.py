"""The ROS 2 executable of eaxle_tv, kept small: signals are handled before the node is imported."""

from __future__ import annotations

from eaxle_runtime.rosmain import run_node


def allocator() -> int:
    """``ros2 run eaxle_tv allocator``."""
    return run_node("eaxle_tv.allocator_node:AllocatorNode")
