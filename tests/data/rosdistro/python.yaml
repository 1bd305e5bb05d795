# ros/rosdistro rosdep/python.yaml, the rules of the keys filament-lab uses (ubuntu and debian
# only), copied from 000730dc5f916eb05b15d3f183bd1c17bf1b4722; python3-numba's noble rule and
# python3-rosbags-pip (ros/rosdistro#37795) from the newer e2c2ca16 of a fork, which has them.
python3-catkin-pkg:
  debian: [python3-catkin-pkg]
  ubuntu: [python3-catkin-pkg]
python3-matplotlib:
  debian: [python3-matplotlib]
  ubuntu: [python3-matplotlib]
python3-numba:
  debian: [python3-numba]
  ubuntu: [python3-numba]
python3-numpy:
  debian: [python3-numpy]
  ubuntu: [python3-numpy]
python3-opencv:
  debian: [python3-opencv]
  ubuntu: [python3-opencv]
python3-pytest:
  debian: [python3-pytest]
  ubuntu: [python3-pytest]
python3-rosbags-pip:
  debian:
    pip:
      packages: [rosbags]
  ubuntu:
    pip:
      packages: [rosbags]
python3-ruamel.yaml:
  debian:
    buster: [python3-ruamel.yaml]
    jessie: [python3-ruamel.yaml]
    stretch: [python3-ruamel.yaml]
  ubuntu: [python3-ruamel.yaml]
python3-scipy:
  debian: [python3-scipy]
  ubuntu: [python3-scipy]
python3-skimage:
  debian: [python3-skimage]
  ubuntu: [python3-skimage]
python3-tqdm:
  debian: [python3-tqdm]
  ubuntu: [python3-tqdm]
python3-yaml:
  debian: [python3-yaml]
  ubuntu: [python3-yaml]
