"""The controller nodes only — supervisor, allocator, CAN bridge — for HIL against a real or vcan bus.

    ros2 launch eaxle_bringup controller.launch.py interface:=socketcan channel:=vcan0 \\
        [mode:=2B clutch:=C1] [use_sim_time:=false] [layout:=controller] [params_file:=FILE]

The bridge sends the allocator's setpoints on the given python-can interface and channel and reads
the inverters' and the clutch actuator's feedback from it. The nodes' defaults come from their own
parameter files; ``params_file`` adds one for every node. With ``use_sim_time:=true`` they follow a
``/clock`` (``ros2 run eaxle_plant sim`` with the ECU emulator ``ros2 run eaxle_can ecu`` on the same
bus); against hardware keep the default, the wall clock. ``layout:=controller`` runs the three in
one process (``ros2 run eaxle_bringup controller --clock ros``: in-process messages between them,
timers on the same clock).
"""

from __future__ import annotations

from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

MODES = ["auto", "1", "2A", "2B", "3"]


def arguments() -> list[DeclareLaunchArgument]:
    return [
        DeclareLaunchArgument("interface", default_value="socketcan",
                              description="python-can interface of the bridge (socketcan, pcan, kvaser, "
                                          "udp_multicast, …)"),
        DeclareLaunchArgument("channel", default_value="vcan0",
                              description="python-can channel (vcan0, can0; a multicast group for udp_multicast)"),
        DeclareLaunchArgument("bitrate", default_value="1000000", description="bit/s (hardware interfaces)"),
        DeclareLaunchArgument("mode", default_value="auto", choices=MODES,
                              description="auto: the supervisor decides; 1, 2A, 2B, 3: force that mode"),
        DeclareLaunchArgument("clutch", default_value="", choices=["", "C1", "C2"],
                              description="the clutch of a forced 2A/2B"),
        DeclareLaunchArgument("use_sim_time", default_value="false", choices=["true", "false"],
                              description="follow /clock (a simulated plant) instead of the wall clock"),
        DeclareLaunchArgument("layout", default_value="nodes", choices=["nodes", "controller"],
                              description="nodes: one process per node; controller: the three in one process"),
        DeclareLaunchArgument("params_file", default_value="",
                              description="an extra ROS 2 parameter file for every node"),
    ]  # fmt: skip


def launch_setup(context: LaunchContext) -> list[Node]:
    def arg(name: str) -> str:
        return LaunchConfiguration(name).perform(context)

    files = [arg("params_file")] if arg("params_file") else []
    clock = ["-p", f"use_sim_time:={arg('use_sim_time')}"]
    # as strings: a mode "1" must not become an integer
    supervisor = {"forced_mode": ParameterValue(arg("mode"), value_type=str)}
    if arg("clutch"):
        supervisor["forced_clutch"] = ParameterValue(arg("clutch"), value_type=str)
    bridge = {"interface": arg("interface"), "channel": arg("channel"), "bitrate": int(arg("bitrate"))}
    if arg("layout") == "controller":  # no `name`: it would rename every node of the process
        return [
            Node(package="eaxle_bringup", executable="controller", arguments=["--clock", "ros"],
                 parameters=[*files, supervisor, bridge], ros_arguments=clock, output="screen"),
        ]  # fmt: skip
    return [
        Node(package="eaxle_supervisor", executable="supervisor", name="supervisor",
             parameters=[*files, supervisor], ros_arguments=clock, output="screen"),
        Node(package="eaxle_tv", executable="allocator", name="allocator",
             parameters=files, ros_arguments=clock, output="screen"),
        Node(package="eaxle_can", executable="bridge", name="bridge",
             parameters=[*files, bridge], ros_arguments=clock, output="screen"),
    ]  # fmt: skip


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([*arguments(), OpaqueFunction(function=launch_setup)])
