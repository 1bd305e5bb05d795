"""The filament-lab topic contract and MCAP bag I/O.

Every other package reads and writes through this one: topic names and types, the /arena
description and its validation, the Frame that analysis consumes, the rosbag2 MCAP writer and the
streaming reader with its fast PoseArray path, and the recorder and replay nodes. The bag I/O
imports no ROS; only the nodes (recorder, replay, rosnode, nodestart) import rclpy.
"""

__version__ = "0.1.0"

#: The package's modules (each imported by name: the package imports none of them).
__all__ = [
    "cdr", "contract", "errors", "frames", "nodestart", "packaging", "params", "reader",
    "recorder", "replay", "rosnode", "values", "writer", "yamlfile",
]
