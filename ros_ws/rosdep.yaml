# rosdep keys filament-lab needs that ros/rosdistro does not define (pip-only PyPI packages).
# On a Jazzy install, once:
#   echo "yaml file://$PWD/ros_ws/rosdep.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-filament-lab.list
#   rosdep update
# then: rosdep install --from-paths ros_ws/src --ignore-src -y
python3-dask-distributed-pip:
  debian:
    pip:
      packages: ['dask[distributed]']
  fedora:
    pip:
      packages: ['dask[distributed]']
  osx:
    pip:
      packages: ['dask[distributed]']
  ubuntu:
    pip:
      packages: ['dask[distributed]']
python3-foxglove-sdk-pip:
  debian:
    pip:
      packages: [foxglove-sdk]
  fedora:
    pip:
      packages: [foxglove-sdk]
  osx:
    pip:
      packages: [foxglove-sdk]
  ubuntu:
    pip:
      packages: [foxglove-sdk]
python3-mcap-pip:
  debian:
    pip:
      packages: [mcap]
  fedora:
    pip:
      packages: [mcap]
  osx:
    pip:
      packages: [mcap]
  ubuntu:
    pip:
      packages: [mcap]
