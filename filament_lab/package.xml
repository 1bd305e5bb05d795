<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>filament_lab</name>
  <version>0.1.0</version>
  <description>The workflows across the simulator and the analysis (sweep, compare, figures) and the filament-lab command line.</description>
  <maintainer email="maintainers@filament-lab.org">filament-lab maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>filament_lab_bags</exec_depend>
  <exec_depend>filament_lab_analysis</exec_depend>
  <exec_depend>filament_lab_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-dask-distributed-pip</exec_depend>
  <exec_depend>python3-scipy</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
