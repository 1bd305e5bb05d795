"""ROS 2 node ``replay``: publish a bag with its original timing, and /clock.

The project's own ``ros2 bag play``. Messages go out in log-time order, as ``ros2 bag play``
sends them, where a file has an index (a bag written topic by topic plays as recorded); a
bag torn by a crash has none and plays in file order, up to the tear (with one warning).
Chunks are read as their time comes, so a long bag replays in flat memory
(:func:`filament_lab_bags.reader.file_records`). Each message is published as the
raw CDR it was recorded as, on a publisher with the QoS it was offered with (transient-local
stays latched; everything else is published reliable, which every subscriber matches).
/clock carries the bag time of each message just before it; a recorded /clock is not
republished.

Parameters: :data:`PARAMETERS` (the node reference's table). With ``recorded_analysis``
``auto`` (the default), a bag's recorded ``/analysis/*`` are dropped when another node already
publishes that topic (an analysis node beside the replay, whose output they would otherwise
double) and kept otherwise; either way the log says so once.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from mcap.stream_reader import Channel, Message, Schema
from rosbags.rosbag2.metadata import parse_qos
from rosgraph_msgs.msg import Clock

from . import cdr, rosnode
from .contract import CHAIN_TOPIC, CLOCK_TOPIC, TRACERS_TOPIC, channel_problem
from .params import STRING_ARRAY, Param
from .reader import bag_files, file_records, torn

_FRAME_TOPICS = (CHAIN_TOPIC, TRACERS_TOPIC)
#: The values of ``recorded_analysis``.
RECORDED_ANALYSIS = ("auto", "drop", "remap", "keep")
_ANALYSIS = "/analysis/"
_REMAPPED = "/recorded"
#: The timer's period (s): how late after its time a message may go out.
_PERIOD_S = 0.002
#: Longest wall time one timer call publishes before the executor gets control back (s).
_BUDGET_S = 0.05


#: The replay's parameters: the node reference is made from these rows.
PARAMETERS = (
    Param(name="bag", default="", required=True,
          description="The rosbag2 directory or .mcap file to play."),
    Param(name="rate", default=1.0, positive=True, live=True,
          description="Playback speed factor (2 = twice as fast)."),
    Param(name="loop", default=False, live=True,
          description="Start again at the end (bag time, and /clock, jump back)."),
    Param(name="start_offset", default=0.0, unit="s", minimum=0.0,
          description="Skip the first seconds of the bag (latched topics are still sent)."),
    Param(name="topics", default=STRING_ARRAY,
          description="Replay only these topics; none given replays all."),
    Param(name="wait_for_subscribers", default=0, minimum=0,
          description="Before the first frame, wait until /chain and /tracers each have this "
                      "many subscribers (at most wait_timeout_s), so that nothing is missed."),
    Param(name="wait_timeout_s", default=10.0, unit="s", minimum=0.0,
          description="The longest wait for wait_for_subscribers."),
    Param(name="recorded_analysis", default="auto", choices=RECORDED_ANALYSIS,
          description="What becomes of a bag's recorded /analysis/*: drop, remap (to "
                      "/recorded/analysis/…), keep, or auto (drop when another node publishes "
                      "that topic)."),
)


class ReplayNode(rosnode.FilamentNode):
    """Publishes a recorded bag."""

    #: ``ros2 param set use_sim_time`` is refused: this node is the clock.
    fixed_parameters = rosnode.CLOCK_SOURCE

    def __init__(self) -> None:
        super().__init__("replay", PARAMETERS)  # a typo (`bg:=`) is named before 'bag' is missed
        param = self.param
        self.rate = param["rate"]
        self.wanted = rosnode.topic_names(param["topics"])
        self.recorded_analysis = param["recorded_analysis"]
        self._analysis_said = False
        self.files = bag_files(Path(param["bag"]))
        self.loop = param["loop"]
        self.start_offset_ns = int(param["start_offset"] * 1e9)
        self.gate = rosnode.SubscriberGate(self, param["wait_for_subscribers"],
                                           timeout_s=param["wait_timeout_s"])
        self.clock_pub = self.create_publisher(Clock, CLOCK_TOPIC, rosnode.FRAMES_OUT)
        self.publishers_by_channel: dict[int, Any] = {}
        self.publishers_by_topic: dict[str, Any] = {}
        self.n_published = 0
        self.warning: str | None = None
        self.start_ns: int | None = None
        self.wall0: float | None = None
        self.done = False
        self.tick_deadline = 0.0
        self.player = self._play()
        # Wall time, whatever use_sim_time says: this node is where /clock comes from.
        self.create_timer(_PERIOD_S, self._tick, clock=rosnode.steady())

    def _records(self) -> Iterator[object]:
        for file in self.files:
            with file.open("rb") as raw:
                try:
                    yield from file_records(raw)
                except Exception as err:  # noqa: BLE001 - a torn file ends the replay, not the node
                    self.warning = (f"{file.name} is truncated or damaged ({torn(err)}): the "
                                    "replay ends there")
                    return

    def _publisher(self, channel: Channel, schemas: dict[int, str]) -> Any:
        if channel.topic == CLOCK_TOPIC or (self.wanted and channel.topic not in self.wanted):
            return None
        if channel.topic in self.publishers_by_topic:
            return self.publishers_by_topic[channel.topic]
        msgtype = schemas.get(channel.schema_id, "")
        problem = channel_problem(channel.topic, msgtype, channel.message_encoding)
        if problem:  # its bytes would go out as CDR of the contract's type
            self.get_logger().warning(f"not replaying {channel.topic}: {problem}")
            self.publishers_by_topic[channel.topic] = None
            return None
        try:
            cls = rosnode.message_class(msgtype)
            offered = parse_qos(channel.metadata.get("offered_qos_profiles") or "[]")
        except Exception as err:  # noqa: BLE001 - one unknown topic must not stop the others
            self.get_logger().warning(f"not replaying {channel.topic}: {err}")
            self.publishers_by_topic[channel.topic] = None
            return None
        topic = self._analysis_topic(channel.topic)
        if topic is None:
            self.publishers_by_topic[channel.topic] = None
            return None
        pub = self.create_publisher(cls, topic, rosnode.from_bag_qos(channel.topic, offered))
        self.publishers_by_topic[channel.topic] = pub
        return pub

    def _analysis_topic(self, topic: str) -> str | None:
        """Where a recorded topic goes out (``recorded_analysis``); None: left out."""
        if not topic.startswith(_ANALYSIS) or self.recorded_analysis == "keep":
            return topic
        mode = self.recorded_analysis
        if mode == "auto":
            mode = "drop" if self.count_publishers(topic) > 0 else "keep"
        if mode == "keep":
            return topic
        if not self._analysis_said:
            self._analysis_said = True
            self.get_logger().info(
                "the bag's recorded /analysis/* are left out: an analysis node publishes them "
                "here (recorded_analysis:=remap replays them under /recorded/analysis/…)"
                if mode == "drop" else
                "the bag's recorded /analysis/* go out under /recorded/analysis/…")
        return None if mode == "drop" else _REMAPPED + topic

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """``rate`` and ``loop``."""
        return {"rate": self._set_rate, "loop": self._set_loop}

    def _set_rate(self, rate: float) -> None:
        if self.wall0 is not None and self.start_ns is not None:
            # The bag time reached so far stays where it is; only what follows changes speed.
            now = time.monotonic()
            self.start_ns += int((now - self.wall0) * self.rate * 1e9)
            self.wall0 = now
        self.rate = rate

    def _set_loop(self, loop: bool) -> None:
        self.loop = loop

    def _play(self) -> Iterator[None]:
        """The bag as a generator: it publishes every message that is due and yields when the
        next one lies in the future (the timer comes back), again and again with ``loop``."""
        while True:
            published = self.n_published
            schemas: dict[int, str] = {}
            channel_topics: dict[int, str] = {}
            self.start_ns, self.wall0 = None, None
            last_clock = None
            for record in self._records():
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    self.publishers_by_channel[record.id] = self._publisher(record, schemas)
                    channel_topics[record.id] = record.topic
                elif isinstance(record, Message):
                    pub = self.publishers_by_channel.get(record.channel_id)
                    if pub is None:
                        continue
                    if self.start_ns is None:
                        self.start_ns = record.log_time + self.start_offset_ns
                    if record.log_time < self.start_ns:
                        if pub.qos_profile.durability == rosnode.LATCHED.durability:
                            pub.publish(record.data)
                            self.n_published += 1
                        continue
                    if channel_topics[record.channel_id] in _FRAME_TOPICS:
                        # Every frame publisher so far: the ones a bag declares up front are
                        # waited for together, one whose channel comes later when it comes.
                        frames = [p for t, p in self.publishers_by_topic.items()
                                  if t in _FRAME_TOPICS and p is not None]
                        waited = time.monotonic()
                        while not self.gate.poll(frames):
                            yield
                        if self.wall0 is not None:  # the schedule resumes after a wait
                            self.wall0 += time.monotonic() - waited
                    if self.wall0 is None:
                        self.wall0 = time.monotonic()
                    while (self.wall0 + (record.log_time - self.start_ns) * 1e-9 / self.rate
                           > time.monotonic()):
                        yield
                    if record.log_time != last_clock:
                        self.clock_pub.publish(cdr.serialize_clock(record.log_time))
                        last_clock = record.log_time
                    pub.publish(record.data)
                    self.n_published += 1
                    if time.monotonic() > self.tick_deadline:
                        yield  # far behind (a high rate): let the executor serve the rest
            if self.warning:
                self.get_logger().warning(self.warning)
                self.warning = None
            missing = sorted(set(self.wanted or ()) - set(channel_topics.values()))
            if missing and published == 0:
                self.get_logger().warning(f"topics not in the bag: {', '.join(missing)}")
            if self.n_published == published and self.start_offset_ns:
                self.get_logger().warning(
                    f"start_offset {self.start_offset_ns / 1e9:g} s is past the end of the bag: "
                    "nothing to replay")
                return
            if not self.loop:
                return

    def _tick(self) -> None:
        self.tick_deadline = time.monotonic() + _BUDGET_S
        try:
            next(self.player)
        except StopIteration:
            self.done = True

    def finish(self, *, interrupted: bool) -> None:
        """Let reliable readers catch up (unless interrupted); a summary line."""
        if not interrupted:
            rosnode.drain(self, [p for p in (*self.publishers_by_topic.values(),
                                             self.clock_pub) if p is not None])
        print(f"replay: published {self.n_published} messages", file=sys.stderr)


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run filament_lab_bags replay``."""
    return rosnode.run("replay", ReplayNode, args)


if __name__ == "__main__":
    sys.exit(main())
