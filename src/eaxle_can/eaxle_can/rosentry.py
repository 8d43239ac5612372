"""The ROS 2 executables of eaxle_can, kept small: signals are handled before the nodes are imported."""

from __future__ import annotations

from eaxle_runtime.rosmain import run_node


def bridge() -> int:
    """``ros2 run eaxle_can bridge``: the CAN bridge."""
    return run_node("eaxle_can.bridge_node:BridgeNode")


def ecu() -> int:
    """``ros2 run eaxle_can ecu``: the ECU emulator."""
    return run_node("eaxle_can.ecu_node:EcuNode")
