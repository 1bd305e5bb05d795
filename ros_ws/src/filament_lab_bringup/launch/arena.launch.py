"""At the arena: camera → tracker_node → analysis_node, everything recorded to MCAP.

    ros2 launch filament_lab_bringup arena.launch.py system:=robot source:=0
    ros2 launch filament_lab_bringup arena.launch.py system:=worm source:=worms.mp4 \
        output:=runs/worm-007

Arguments: ``system`` (robot or worm: picks config/track_<system>.yaml), ``track_config``
(another tracking YAML), ``source`` (camera index, video file or stream URL), ``output`` (the
bag directory, never overwritten; default runs/arena-<system>-<date>), ``record`` (true/false),
``source_kind`` (auto: a video file is played once and the launch then shuts down with a closed
bag; live: reconnect as to a camera). Time is the wall clock (no /clock from a camera).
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
    system = LaunchConfiguration("system")
    # The analysis holds its first results until the recorder, when there is one, subscribes.
    analysis_waits = PythonExpression(["1 if '", LaunchConfiguration("record"),
                                       "'.lower() in ('true', '1') else 0"])
    return LaunchDescription(checked([
        DeclareLaunchArgument("system", default_value="robot", description="robot or worm"),
        DeclareLaunchArgument(
            "track_config", description="tracking YAML (HSV ranges, sizes)",
            default_value=[PathJoinSubstitution([config, "track_"]), system, ".yaml"]),
        DeclareLaunchArgument("source", default_value="0",
                              description="camera index, video file or stream URL"),
        DeclareLaunchArgument("source_kind", default_value="auto",
                              description="auto, file (played once) or live (reconnects)"),
        DeclareLaunchArgument(
            "output", default_value=time.strftime("runs/arena-%Y%m%d-%H%M%S"),
            description="bag directory to write (must not exist)"),
        DeclareLaunchArgument("record", default_value="true", description="run the recorder"),
        Node(package="filament_lab_bags", executable="recorder", name="recorder", output="screen",
             on_exit=Shutdown(),
             condition=IfCondition(LaunchConfiguration("record")),
             parameters=[PathJoinSubstitution([config, "recorder.yaml"]),
                         {"output": LaunchConfiguration("output")}]),
        Node(package="filament_lab_analysis", executable="analysis_node", name="analysis_node",
             output="screen", on_exit=Shutdown(),
             parameters=[PathJoinSubstitution([config, "analysis.yaml"]),
                         {"wait_for_subscribers": analysis_waits}]),
        Node(package="filament_lab_tracker", executable="tracker_node", name="tracker_node",
             output="screen", on_exit=Shutdown(),
             parameters=[PathJoinSubstitution([config, "tracker.yaml"]),
                         {"config": LaunchConfiguration("track_config"),
                          "source": LaunchConfiguration("source"),
                          "source_kind": LaunchConfiguration("source_kind")}]),
    ]))
