"""colcon test: each launch file loads with the real ``launch`` and names installed executables;
package.xml declares what the launch files import."""

from pathlib import Path

import pytest
from ament_index_python.packages import get_package_prefix
from filament_lab_bags import packaging

PACKAGE = Path(__file__).resolve().parents[1]
LAUNCH = sorted((PACKAGE / "launch").glob("*.launch.py"))


def test_package_xml_declares_every_import():
    assert packaging.undeclared(PACKAGE) == []


@pytest.mark.parametrize("path", LAUNCH, ids=lambda p: p.name)
def test_launch_file_loads_and_names_installed_executables(path):
    from launch import LaunchContext
    from launch.actions import DeclareLaunchArgument, OpaqueFunction
    from launch.launch_description_sources import get_launch_description_from_python_launch_file
    from launch_ros.actions import Node

    description = get_launch_description_from_python_launch_file(str(path))
    context = LaunchContext()
    nodes = []
    for entity in description.entities:  # the file's own order, as ros2 launch visits it
        if isinstance(entity, DeclareLaunchArgument):
            if entity.default_value is None:
                context.launch_configurations[entity.name] = "given"
            entity.visit(context)
        elif isinstance(entity, Node):
            nodes.append(entity)
        elif isinstance(entity, OpaqueFunction):  # the argument check, sim.launch.py's sim_node
            nodes += [n for n in entity.execute(context) or [] if isinstance(n, Node)]
    assert len(nodes) == 3
    for node in nodes:
        package, executable = node.node_package, node.node_executable
        assert (Path(get_package_prefix(package)) / "lib" / package / executable).is_file()
