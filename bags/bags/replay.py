"""ROS 2 node ``replay``: publish a bag with its original timing, and /clock.

The project's own ``ros2 bag play``. Records are streamed (one chunk in memory at a time, so
a long bag replays in flat memory) from the rosbag2 directory or ``.mcap`` file, including a
bag torn by a crash (it stops at the tear with one warning). Each message is published as the
raw CDR it was recorded as, on a publisher with the QoS it was offered with (transient-local
stays latched; everything else is published reliable, which every subscriber matches).
/clock carries the bag time of each message just before it; a recorded /clock is not
republished.

Parameters:
- ``bag`` (required): rosbag2 directory or ``.mcap`` file.
- ``rate`` (1.0): playback speed factor (2 = twice as fast).
- ``loop`` (false): start again at the end (bag time, and /clock, jump back).
- ``start_offset`` (0.0 s): skip the first seconds of the bag (latched topics are still sent).
- ``topics``: replay only these (default all).
- ``wait_for_subscribers`` (0): before the first frame, wait until /chain and /tracers each
  have this many subscribers (at most ``wait_timeout_s``, 10 s), so that nothing is missed.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from pathlib import Path

from mcap.stream_reader import Channel, Message, Schema, StreamReader
from rclpy.node import Node
from rosbags.rosbag2.metadata import parse_qos
from rosgraph_msgs.msg import Clock

from . import cdr, rosnode
from .contract import CHAIN_TOPIC, CLOCK_TOPIC, TRACERS_TOPIC
from .reader import bag_files

_FRAME_TOPICS = (CHAIN_TOPIC, TRACERS_TOPIC)


class ReplayNode(Node):
    """Publishes a recorded bag."""

    def __init__(self) -> None:
        super().__init__("replay")
        self.declare_parameter("bag", "")
        self.declare_parameter("loop", False)
        self.declare_parameter("wait_for_subscribers", 0)
        bag = str(self.get_parameter("bag").value or "")
        if not bag:
            raise ValueError("parameter 'bag' (a rosbag2 directory or .mcap file) is required")
        self.files = bag_files(Path(bag))
        self.rate = rosnode.number(self, "rate", 1.0)
        if not self.rate > 0:
            raise ValueError(f"rate must be positive, got {self.rate}")
        self.loop = bool(self.get_parameter("loop").value)
        self.start_offset_ns = int(rosnode.number(self, "start_offset", 0.0) * 1e9)
        if self.start_offset_ns < 0:
            raise ValueError("start_offset must be non-negative")
        self.wanted = rosnode.topic_set(self, "topics")
        self.min_subscribers = int(self.get_parameter("wait_for_subscribers").value)
        self.wait_timeout_s = rosnode.number(self, "wait_timeout_s", 10.0)
        self.clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, rosnode.FRAMES_OUT)
        self.publishers_by_channel: dict[int, object] = {}
        self.publishers_by_topic: dict[str, object] = {}
        self.n_published = 0
        self.warning: str | None = None

    def _records(self) -> Iterator[object]:
        for file in self.files:
            with file.open("rb") as raw:
                try:
                    yield from StreamReader(raw, record_size_limit=None).records
                except Exception as err:  # noqa: BLE001 - a torn file ends the replay, not the node
                    self.warning = f"{file.name} is truncated or damaged ({type(err).__name__})"
                    return

    def _publisher(self, channel: Channel, schemas: dict[int, str]) -> object | None:
        if channel.topic == CLOCK_TOPIC or (self.wanted and channel.topic not in self.wanted):
            return None
        if channel.topic in self.publishers_by_topic:
            return self.publishers_by_topic[channel.topic]
        msgtype = schemas.get(channel.schema_id, "")
        try:
            cls = rosnode.message_class(msgtype)
            offered = parse_qos(channel.metadata.get("offered_qos_profiles", "[]"))
        except Exception as err:  # noqa: BLE001 - one unknown topic must not stop the others
            self.get_logger().warning(f"not replaying {channel.topic}: {err}")
            self.publishers_by_topic[channel.topic] = None
            return None
        pub = self.create_publisher(cls, channel.topic, rosnode.from_bag_qos(offered))
        self.publishers_by_topic[channel.topic] = pub
        return pub

    def _wait_for_subscribers(self) -> None:
        frames = [self.publishers_by_topic[t] for t in _FRAME_TOPICS
                  if self.publishers_by_topic.get(t) is not None]
        rosnode.wait_for_subscribers(self, frames, self.min_subscribers,
                                     timeout_s=self.wait_timeout_s)
        self.min_subscribers = 0

    def _play_once(self) -> None:
        schemas: dict[int, str] = {}
        start_ns: int | None = None
        wall0 = 0.0
        last_clock = None
        for record in self._records():
            if isinstance(record, Schema):
                schemas[record.id] = record.name
            elif isinstance(record, Channel):
                self.publishers_by_channel[record.id] = self._publisher(record, schemas)
            elif isinstance(record, Message):
                pub = self.publishers_by_channel.get(record.channel_id)
                if pub is None:
                    continue
                latched = pub.qos_profile.durability == rosnode.LATCHED.durability
                if start_ns is None:
                    start_ns = record.log_time + self.start_offset_ns
                if record.log_time < start_ns:
                    if latched:
                        pub.publish(record.data)
                    continue
                if self.min_subscribers:
                    self._wait_for_subscribers()
                if wall0 == 0.0:
                    wall0 = time.monotonic()
                due = wall0 + (record.log_time - start_ns) * 1e-9 / self.rate
                if not rosnode.sleep_until(self, due):
                    return
                if record.log_time != last_clock:
                    self.clock_pub.publish(cdr.serialize_clock(record.log_time))
                    last_clock = record.log_time
                pub.publish(record.data)
                self.n_published += 1

    def spin(self) -> None:
        """Play the bag (again and again with ``loop``), then let reliable readers catch up."""
        while True:
            self._play_once()
            if self.warning:
                self.get_logger().warning(self.warning)
            if not self.loop or not self.context.ok():
                break
        rosnode.drain(self, [p for p in (*self.publishers_by_topic.values(), self.clock_pub)
                             if p is not None])
        print(f"replay: published {self.n_published} messages", file=sys.stderr)


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run bags replay``."""
    return rosnode.run("replay", ReplayNode, args)


if __name__ == "__main__":
    sys.exit(main())
