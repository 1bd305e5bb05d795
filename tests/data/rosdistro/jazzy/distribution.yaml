%YAML 1.1
# ros/rosdistro jazzy/distribution.yaml, trimmed to the release repositories whose packages
# filament-lab's package.xml files name (format 2, as upstream). Versions are those of the
# ros-jazzy wheels and vendored sources the tests run (../shared/ros2-cli/build.sh).
---
release_platforms:
  rhel: ['9']
  ubuntu: [noble]
repositories:
  ament_index:
    release:
      packages: [ament_index_cpp, ament_index_python]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/ament_index-release.git
      version: 1.8.1-1
    status: maintained
  common_interfaces:
    release:
      packages: [actionlib_msgs, common_interfaces, diagnostic_msgs, geometry_msgs, nav_msgs,
                 sensor_msgs, sensor_msgs_py, shape_msgs, std_msgs, std_srvs, stereo_msgs,
                 trajectory_msgs, visualization_msgs]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/common_interfaces-release.git
      version: 5.3.6-1
    status: maintained
  launch:
    release:
      packages: [launch, launch_pytest, launch_testing, launch_testing_ament_cmake, launch_xml,
                 launch_yaml]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/launch-release.git
      version: 3.4.3-1
    status: developed
  launch_ros:
    release:
      packages: [launch_ros, launch_testing_ros, ros2launch]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/launch_ros-release.git
      version: 0.26.6-1
    status: maintained
  rcl_interfaces:
    release:
      packages: [action_msgs, builtin_interfaces, composition_interfaces, lifecycle_msgs,
                 rcl_interfaces, rosgraph_msgs, service_msgs, statistics_msgs, test_msgs,
                 type_description_interfaces]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/rcl_interfaces-release.git
      version: 2.0.2-1
    status: maintained
  rclpy:
    release:
      packages: [rclpy]
      tags: {release: 'release/jazzy/{package}/{version}'}
      url: https://github.com/ros2-gbp/rclpy-release.git
      version: 7.1.6-1
    status: maintained
type: distribution
version: 2
