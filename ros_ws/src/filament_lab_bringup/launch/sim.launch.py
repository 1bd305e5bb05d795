"""Live simulation: sim_node → analysis_node, everything recorded to MCAP.

    ros2 launch filament_lab_bringup sim.launch.py preset:=paper
    ros2 launch filament_lab_bringup sim.launch.py preset:=robot real_time_factor:=1.0 \
        output:=runs/robot-001

Arguments: ``preset`` (picks config/sim_<preset>.yaml), ``params_file`` (another sim_node YAML),
``duration`` (τ̃, 0 = until Ctrl-C), ``real_time_factor`` (0 = as fast as possible), ``output``
(the bag directory, never overwritten; default runs/sim-<preset>-<date>), ``record``
(true/false), ``use_sim_time`` for the analysis and the recorder (default true: they follow
/clock); and the simulator's ``kappa``, ``n_beads``, ``n_tracers``, ``seed``, ``f_p``,
``arena_diameter`` (empty by default: the preset's). An argument the file does not declare
stops the launch with the nearest name.
"""

import time

from filament_lab_bringup.arguments import checked, sim_arguments, sim_overrides
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, Shutdown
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
    preset = LaunchConfiguration("preset")
    use_sim_time = LaunchConfiguration("use_sim_time")

    def sim(context: object) -> list[Node]:
        return [Node(package="filament_lab_sim", executable="sim_node", name="sim_node",
                     output="screen", on_exit=Shutdown(),
                     parameters=[LaunchConfiguration("params_file"),
                                 {"preset": preset,
                                  "duration": LaunchConfiguration("duration"),
                                  "real_time_factor": LaunchConfiguration("real_time_factor"),
                                  "wait_for_subscribers": subscribers,
                                  **sim_overrides(context)}])]

    arguments = [
        DeclareLaunchArgument("preset", default_value="paper",
                              description="sim preset: paper, robot, worm, atlas_*"),
        DeclareLaunchArgument(
            "params_file", description="sim_node parameter YAML",
            default_value=[PathJoinSubstitution([config, "sim_"]), preset, ".yaml"]),
        DeclareLaunchArgument("duration", default_value="0.0",
                              description="simulated time to run (τ̃); 0 = until stopped"),
        DeclareLaunchArgument("real_time_factor", default_value="0.0",
                              description="simulated s per wall s; 0 = as fast as possible"),
        DeclareLaunchArgument(
            "output", default_value=time.strftime("runs/sim-%Y%m%d-%H%M%S"),
            description="bag directory to write (must not exist)"),
        DeclareLaunchArgument("record", default_value="true", description="run the recorder"),
        DeclareLaunchArgument("use_sim_time", default_value="true",
                              description="analysis and recorder follow /clock"),
        *sim_arguments(),
    ]
    return LaunchDescription(checked([
        *arguments,
        Node(package="filament_lab_bags", executable="recorder", name="recorder", output="screen",
             on_exit=Shutdown(),
             condition=IfCondition(LaunchConfiguration("record")),
             parameters=[PathJoinSubstitution([config, "recorder.yaml"]),
                         {"output": LaunchConfiguration("output"),
                          "use_sim_time": use_sim_time}]),
        Node(package="filament_lab_analysis", executable="analysis_node", name="analysis_node",
             output="screen", on_exit=Shutdown(),
             parameters=[PathJoinSubstitution([config, "analysis.yaml"]),
                         {"use_sim_time": use_sim_time,
                          "wait_for_subscribers": analysis_waits}]),
        OpaqueFunction(function=sim),
    ]))
