"""Replay a bag through the live analysis (and optionally record the analysis).

    ros2 launch filament_lab_bringup replay.launch.py bag:=runs/sim-20261214-120000 rate:=4.0

Arguments: ``bag`` (rosbag2 directory or .mcap file; required), ``rate`` (speed factor),
``loop`` (true/false), ``start_offset`` (s), ``record`` (false by default; true writes the
replayed topics and /analysis/* to ``output``), ``recorded_analysis`` (``drop`` by default:
the bag's own /analysis/* are left out, since the analysis node here publishes them anew;
``remap`` replays them under /recorded/analysis/…). The analysis subscribes reliably and follows
the replayed /clock, so its results equal ``filament-lab reprocess`` of the same bag.
"""

import time

from filament_lab_bringup.arguments import checked
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, Shutdown
from launch.conditions import IfCondition
from launch.substitutions import (
    LaunchConfiguration,
    PathJoinSubstitution,
    PythonExpression,
)
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare


def generate_launch_description() -> LaunchDescription:
    config = PathJoinSubstitution([FindPackageShare("filament_lab_bringup"), "config"])
    # The source starts once the analysis, and the recorder when there is one, subscribe; the
    # analysis holds its first results until the recorder subscribes to them too.
    recording = ["'", LaunchConfiguration("record"), "'.lower() in ('true', '1')"]
    subscribers = PythonExpression(["2 if ", *recording, " else 1"])
    analysis_waits = PythonExpression(["1 if ", *recording, " else 0"])
    return LaunchDescription(checked([
        DeclareLaunchArgument("bag", description="rosbag2 directory or .mcap file"),
        DeclareLaunchArgument("rate", default_value="1.0", description="playback speed factor"),
        DeclareLaunchArgument("loop", default_value="false", description="start again at the end"),
        DeclareLaunchArgument("start_offset", default_value="0.0",
                              description="skip the first seconds of the bag"),
        DeclareLaunchArgument("record", default_value="false",
                              description="record the replay and its analysis"),
        DeclareLaunchArgument("recorded_analysis", default_value="drop",
                              description="the bag's own /analysis/*: drop (the analysis here "
                                          "publishes them anew) or remap (/recorded/analysis/…)"),
        DeclareLaunchArgument(
            "output", default_value=time.strftime("runs/replay-%Y%m%d-%H%M%S"),
            description="bag directory to write when record is true (must not exist)"),
        Node(package="filament_lab_bags", executable="recorder", name="recorder", output="screen",
             on_exit=Shutdown(),
             condition=IfCondition(LaunchConfiguration("record")),
             parameters=[PathJoinSubstitution([config, "recorder.yaml"]),
                         {"output": LaunchConfiguration("output"), "use_sim_time": True}]),
        Node(package="filament_lab_analysis", executable="analysis_node", name="analysis_node",
             output="screen", on_exit=Shutdown(),
             parameters=[PathJoinSubstitution([config, "analysis.yaml"]),
                         {"use_sim_time": True, "reliable": True, "queue_depth": 1000,
                          "wait_for_subscribers": analysis_waits}]),
        Node(package="filament_lab_bags", executable="replay", name="replay", output="screen",
             on_exit=Shutdown(),
             parameters=[{"bag": LaunchConfiguration("bag"),
                          "rate": LaunchConfiguration("rate"),
                          "loop": LaunchConfiguration("loop"),
                          "start_offset": LaunchConfiguration("start_offset"),
                          "recorded_analysis": LaunchConfiguration("recorded_analysis"),
                          "wait_for_subscribers": subscribers}]),
    ]))
