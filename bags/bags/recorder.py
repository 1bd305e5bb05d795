"""ROS 2 node ``recorder``: every topic it sees (or a given list) into a rosbag2 MCAP directory.

The project's own ``ros2 bag record``: no rosbag2 install is needed. Messages arrive as raw CDR
(``raw=True`` subscriptions, no deserialisation) and go through rosbags (Jazzy typestore, bag
version 9) with :class:`bags.writer.TopicWriter`, which closes the open chunk every
``flush_every_s`` so that ``kill -9`` loses at most that much. SIGINT and SIGTERM close the bag
(index, footer, metadata.yaml). Like rosbag2, the subscription QoS adapts to the publishers
(reliable only if every publisher is, transient-local only if every publisher is), and
topics appearing later are picked up on the next discovery pass.

Parameters:
- ``output`` (required): the bag directory to create; an existing path is refused.
- ``topics``: topics to record; empty (default) records every topic except /rosout and
  /parameter_events.
- ``flush_every_s`` (1.0), ``discovery_period_s`` (0.5), ``depth`` (100), ``compress`` (true).
"""

from __future__ import annotations

import sys
from pathlib import Path

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from . import rosnode
from .errors import FilamentLabError, OutputExistsError
from .writer import TopicWriter, offered_qos

IGNORED = ("/rosout", "/parameter_events")


class RecorderNode(Node):
    """Records topics to MCAP through rosbags."""

    def __init__(self) -> None:
        super().__init__("recorder")
        self.declare_parameter("output", "")
        flush_every_s = rosnode.number(self, "flush_every_s", 1.0)
        discovery_period_s = rosnode.number(self, "discovery_period_s", 0.5)
        self.declare_parameter("depth", 100)
        self.declare_parameter("compress", True)
        self.wanted = rosnode.topic_set(self, "topics")
        # Nothing is created before every parameter is known and valid: a typo (`outptu:=`)
        # is named as such, and a bad value leaves no bag behind.
        rosnode.refuse_undeclared(self)
        output = str(self.get_parameter("output").value or "")
        if not output:
            raise ValueError("parameter 'output' (the bag directory to write) is required")
        self.output = Path(output)
        self.depth = rosnode.integer("depth", self.get_parameter("depth").value, minimum=1)
        for name, seconds in (("flush_every_s", flush_every_s),
                              ("discovery_period_s", discovery_period_s)):
            if not seconds > 0:  # rosnode.number has refused a non-finite one
                raise ValueError(f"parameter {name} must be a positive number of seconds, "
                                 f"got {seconds}")
        try:  # refuses an existing output before anything is created
            self.writer = TopicWriter(self.output,
                                      compress=bool(self.get_parameter("compress").value),
                                      flush_every_s=flush_every_s)
        except OutputExistsError:
            raise OutputExistsError(f"output {self.output} exists; the recorder never "
                                    "overwrites a bag: give another output:=") from None
        self.writer.open()
        self._recording: dict[str, object] = {}
        self._skipped: set[str] = set()
        self._closed = False
        self._discover()
        # Wall time even under use_sim_time: topics must be found (and the file flushed) before
        # and without any /clock.
        self.create_timer(discovery_period_s, self._discover, clock=rosnode.steady())
        # Flushing also on a timer: a quiet topic must not hold its last message in memory.
        self.flush_timer = self.create_timer(self.writer.flush_every_s, self.writer.flush,
                                             clock=rosnode.steady())
        #: What ``ros2 param set`` changes while it records.
        self.live_parameters = {"flush_every_s": self._set_flush_every}
        what = ", ".join(sorted(self.wanted)) if self.wanted else "every topic"
        self.get_logger().info(f"recording {what} to {self.output}")

    def _set_flush_every(self, value: object) -> None:
        seconds = rosnode.as_number("flush_every_s", value)
        if not seconds > 0:
            raise ValueError(f"must be positive, got {seconds}")
        self.writer.flush_every_s = seconds
        self.flush_timer.timer_period_ns = int(seconds * 1e9)
        self.flush_timer.reset()

    def _selected(self, topic: str) -> bool:
        return topic in self.wanted if self.wanted else topic not in IGNORED

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recording or topic in self._skipped or not self._selected(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            msgtype = types[0]
            try:
                cls = rosnode.message_class(msgtype)
                self.writer.add_topic(topic, msgtype,
                                      offered_qos=[offered_qos(p.qos_profile)
                                                   for p in publishers])
            except (FilamentLabError, KeyError):
                self.get_logger().warning(f"not recording {topic}: type {msgtype} is unknown here")
                self._skipped.add(topic)
                continue
            profile = self._subscription_qos(publishers)
            self._recording[topic] = self.create_subscription(
                cls, topic, self._writer_for(topic), profile, raw=True)
            self.get_logger().info(f"recording {topic} [{msgtype}]")

    def _subscription_qos(self, publishers: list) -> QoSProfile:
        profiles = [p.qos_profile for p in publishers]
        reliable = all(p.reliability == ReliabilityPolicy.RELIABLE for p in profiles)
        latched = all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in profiles)
        return QoSProfile(
            depth=self.depth, history=HistoryPolicy.KEEP_LAST,
            reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)

    def _writer_for(self, topic: str):  # noqa: ANN202 - a subscription callback
        clock = self.get_clock()

        def write(data: bytes) -> None:
            if not self._closed:
                self.writer.write(topic, clock.now().nanoseconds, data)

        return write

    def close(self) -> None:
        """Close the bag: index, footer and metadata.yaml."""
        if not self._closed:
            self._closed = True
            self.writer.close()
            print(f"recorder: wrote {self.writer.n_messages} messages on "
                  f"{len(self._recording)} topics to {self.output}", file=sys.stderr)


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run bags recorder``."""
    return rosnode.run("recorder", RecorderNode, args)


if __name__ == "__main__":
    sys.exit(main())
