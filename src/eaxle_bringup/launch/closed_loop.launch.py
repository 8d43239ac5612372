"""The closed loop as ROS 2 processes: plant, supervisor, allocator, CAN bridge, and a recorder.

    ros2 launch eaxle_bringup closed_loop.launch.py scenario:=scenario1_split_mu mode:=2B clutch:=C1 \\
        record:=out/s1_launch [via_can:=true] [realtime:=true] [layout:=controller] [params_file:=FILE]

The run's files are what ``eaxle graph SCENARIO --prepare DIR`` writes (every node's parameters in
one ROS 2 parameter file, the recorder's topics, QoS and run information), so a launched run
records the same bag as ``eaxle graph --ros`` and ``eaxle analyze`` reads it. The plant ``sim`` is
the clock source; by default it steps in lockstep with the controllers' answers, as fast as they
come (the embedded run's schedule); ``realtime:=true`` steps at the wall clock's pace, waiting for
each answer only until the next step's deadline. ``layout:=controller`` runs the supervisor, the
allocator and the bridge in one ``controller`` process (in-process messages between them). The
launch ends by itself when the plant ends the scenario (the others get SIGINT a second
later, so what is still in flight reaches the bag); Ctrl-C stops everything with the bag finalized.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

import yaml
from ament_index_python.packages import get_package_prefix
from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, ExecuteProcess, LogInfo, OpaqueFunction, TimerAction
from launch.conditions import IfCondition
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration, PythonExpression
from launch_ros.actions import Node

MODES = ["auto", "1", "2A", "2B", "3"]
FLUSH = 1.0  # s between the plant's end and the shutdown of the others (in-flight messages reach the bag)


def eaxle_command() -> str:
    """The workspace's ``eaxle`` executable (its interpreter has the nodes' Python dependencies)."""
    return os.path.join(get_package_prefix("eaxle_bringup"), "lib", "eaxle_bringup", "eaxle")


def arguments() -> list[DeclareLaunchArgument]:
    return [
        DeclareLaunchArgument("scenario", default_value="scenario1_split_mu",
                              description="a shipped scenario name (eaxle run --list) or a scenario YAML file"),
        DeclareLaunchArgument("mode", default_value="auto", choices=MODES,
                              description="auto: the supervisor decides; 1, 2A, 2B, 3: force that mode"),
        DeclareLaunchArgument("clutch", default_value="", choices=["", "C1", "C2"],
                              description="the clutch of a forced 2A/2B"),
        DeclareLaunchArgument("record", default_value="",
                              description="bag folder for ros2 bag record -s mcap (must not exist); empty: no bag"),
        DeclareLaunchArgument("via_can", default_value="false", choices=["true", "false"],
                              description="close the loop through the CAN codec: bridge -> udp_multicast bus -> "
                                          "ECU emulator -> plant (keep multicast on a loopback-only network)"),
        DeclareLaunchArgument("realtime", default_value="false", choices=["true", "false"],
                              description="true: the plant steps in real time without waiting for answers; "
                                          "false: lockstep with the controllers, as fast as they answer"),
        DeclareLaunchArgument("layout", default_value="nodes", choices=["nodes", "controller"],
                              description="nodes: every node its own process; controller: supervisor, allocator "
                                          "and bridge in one process (ros2 run eaxle_bringup controller)"),
        DeclareLaunchArgument("params_file", default_value="",
                              description="an extra ROS 2 parameter file for every node (later values win)"),
    ]  # fmt: skip


def prepare(context: LaunchContext) -> dict:
    """Run ``eaxle graph --prepare`` for the launch arguments; return its launch.yaml."""
    arg = {name: LaunchConfiguration(name).perform(context) for name in
           ("scenario", "mode", "clutch", "via_can", "realtime", "params_file", "record", "layout")}  # fmt: skip
    work = Path(tempfile.mkdtemp(prefix="eaxle-launch-"))
    argv = [eaxle_command(), "graph", arg["scenario"], "--prepare", str(work), "--mode", arg["mode"],
            "--layout", arg["layout"]]  # fmt: skip
    if arg["clutch"]:
        argv += ["--clutch", arg["clutch"]]
    if arg["params_file"]:
        argv += ["--params", arg["params_file"]]
    argv += ["--via-can"] * (arg["via_can"] == "true") + ["--realtime"] * (arg["realtime"] == "true")
    if not arg["record"]:  # without a recorder the plant waits for one /clock subscriber fewer
        argv += ["--no-record"]
    res = subprocess.run(argv, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)}: {res.stderr.strip() or res.stdout.strip()}")
    return dict(yaml.safe_load((work / "launch.yaml").read_text()))


def launch_setup(context: LaunchContext) -> list:
    run = prepare(context)
    actions: list = [LogInfo(msg=f"eaxle: parameters in {run['params']}")]
    for node in run["nodes"]:
        remaps = [arg for rule in node["remaps"] for arg in ("-r", rule)]
        on_exit = None
        if node["name"] == "sim":  # the plant ends the scenario: stop the rest (the recorder finalizes)
            on_exit = [TimerAction(period=FLUSH, actions=[EmitEvent(event=Shutdown(reason="the scenario ended"))])]
        actions.append(
            Node(package=node["package"], executable=node["executable"], name=node["name"],
                 parameters=[run["params"]], ros_arguments=remaps, output="screen", on_exit=on_exit)
        )  # fmt: skip
    record = LaunchConfiguration("record").perform(context)
    custom = [f"{k}={v}" for k, v in run["custom_data"].items()]
    actions.append(
        ExecuteProcess(
            cmd=["ros2", "bag", "record", "-s", "mcap", "-o", record, "--use-sim-time",
                 "--qos-profile-overrides-path", run["record_qos"], "--topics", *run["topics"],
                 "--custom-data", *custom],
            name="record", output="screen", sigterm_timeout="30",
            condition=IfCondition(PythonExpression(["'", LaunchConfiguration("record"), "' != ''"])),
        )
    )  # fmt: skip
    return actions


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([*arguments(), OpaqueFunction(function=launch_setup)])
