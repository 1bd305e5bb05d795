"""ROS 2 node ``recorder``: every topic it sees (or a given list) into a rosbag2 MCAP directory.

The project's own ``ros2 bag record``: no rosbag2 install is needed. Messages arrive as raw CDR
(``raw=True`` subscriptions, no deserialisation) and go through rosbags (Jazzy typestore, bag
version 9) with :class:`filament_lab_bags.writer.TopicWriter`, which closes the open chunk every
``flush_every_s`` so that ``kill -9`` loses at most that much. SIGINT and SIGTERM close the bag
(index, footer, metadata.yaml). Like rosbag2, the subscription QoS adapts to the publishers
(reliable only if every publisher is, transient-local only if every publisher is), and
topics appearing later are picked up on the next discovery pass.

Parameters: :data:`PARAMETERS` (the node reference's table).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from . import rosnode
from .errors import FilamentLabError, OutputExistsError
from .params import STRING_ARRAY, Param
from .writer import TopicWriter, offered_qos

IGNORED = ("/rosout", "/parameter_events")


#: The recorder's parameters: the node reference is made from these rows.
PARAMETERS = (
    Param(name="output", default="", required=True,
          description="The bag directory to create; an existing path is refused."),
    Param(name="topics", default=STRING_ARRAY,
          description="Topics to record; none given records every topic except /rosout and "
                      "/parameter_events."),
    Param(name="flush_every_s", default=1.0, unit="s", positive=True, live=True,
          description="Close the open chunk this often, so a crash loses at most this much."),
    Param(name="discovery_period_s", default=0.5, unit="s", positive=True,
          description="How often new topics are looked for."),
    Param(name="depth", default=100, unit="messages", minimum=1,
          description="Queue depth of each subscription."),
    Param(name="compress", default=True, description="zstd-compress the chunks."),
)


class RecorderNode(rosnode.FilamentNode):
    """Records topics to MCAP through rosbags."""

    def __init__(self) -> None:
        # Nothing is created before every parameter is known and valid: a typo (`outptu:=`)
        # is named as such, and a bad value leaves no bag behind.
        super().__init__("recorder", PARAMETERS)
        param = self.param
        self.wanted = rosnode.topic_names(param["topics"])
        self.output = Path(param["output"])
        self.depth = param["depth"]
        flush_every_s, discovery_period_s = param["flush_every_s"], param["discovery_period_s"]
        try:  # refuses an existing output before anything is created
            self.writer = TopicWriter(self.output,
                                      compress=param["compress"],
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
        what = ", ".join(sorted(self.wanted)) if self.wanted else "every topic"
        self.get_logger().info(f"recording {what} to {self.output}")

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """``flush_every_s``."""
        return {"flush_every_s": self._set_flush_every}

    def _set_flush_every(self, seconds: float) -> None:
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
    """Console script and ``ros2 run filament_lab_bags recorder``."""
    return rosnode.run("recorder", RecorderNode, args)


if __name__ == "__main__":
    sys.exit(main())
