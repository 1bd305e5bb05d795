<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>filament_lab_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, parameter YAML per system and the Foxglove layout of filament-lab.</description>
  <maintainer email="maintainers@filament-lab.org">filament-lab maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>filament_lab_bags</exec_depend>
  <exec_depend>filament_lab_analysis</exec_depend>
  <exec_depend>filament_lab_sim</exec_depend>
  <exec_depend>filament_lab_tracker</exec_depend>

  <test_depend>ament_index_python</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
