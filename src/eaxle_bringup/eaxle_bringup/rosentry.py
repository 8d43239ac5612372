"""``ros2 run eaxle_bringup controller``: supervisor, allocator and bridge in one ROS 2 process.

Kept small: signals are handled before the nodes are imported. The nodes and how they meet are
:mod:`eaxle_runtime.ros_host.container`'s (``--nodes``, ``--clock``, ``--help``).
"""

from __future__ import annotations

from eaxle_runtime.rosmain import run_container

#: the node classes the controller process can host, by node name
HOSTABLE = {
    "supervisor": "eaxle_supervisor.supervisor_node:SupervisorNode",
    "allocator": "eaxle_tv.allocator_node:AllocatorNode",
    "bridge": "eaxle_can.bridge_node:BridgeNode",
    "ecu": "eaxle_can.ecu_node:EcuNode",
}
#: what it hosts by default: the controller of the closed loop
CONTROLLER = ("supervisor", "allocator", "bridge")


def controller() -> int:
    """``ros2 run eaxle_bringup controller [--nodes supervisor,allocator,bridge] [--clock stamps|ros]``."""
    return run_container(HOSTABLE, CONTROLLER, "controller")
