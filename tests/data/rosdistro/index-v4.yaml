%YAML 1.1
# A local rosdistro index for rosdep in the tests (the format of ros/rosdistro's index-v4.yaml),
# with the one distribution the project targets.
---
distributions:
  jazzy:
    distribution: [jazzy/distribution.yaml]
    distribution_status: active
    distribution_type: ros2
    python_version: 3
type: index
version: 4
