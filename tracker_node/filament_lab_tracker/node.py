"""ROS 2 node: a camera, file or stream becomes /chain, /tracers, /arena and an annotated image.

A thin adapter over :class:`filament_lab_tracker.video.FrameTracker`. Parameters: :data:`PARAMETERS`
(the node reference's table). With ``source_kind`` ``auto`` a camera index or a URL with
``://`` is live, anything else a file; a source that was missing at start-up and opens later
sets the frame rate it reports then.

A file is played once: at its last frame the node says how many frames it tracked and ends,
so a launch shuts down with a closed bag (it used to start the file again, and a 60-frame
video became a bag of 1 423 frames that read as one run). A file that cannot be opened is one
line and exit status 2 at start. A live source that fails (a camera unplugged, a stream
dropped) is reopened with exponential back-off up to ``reconnect_max_s``; the node keeps
running and logs each loss and recovery once. Frames go through
:class:`filament_lab_tracker.video.HeadHold`, as in ``filament-lab track``: the first ones are held
until the head is known, then /arena (transient-local, built by the same
:func:`filament_lab_tracker.video.arena_of`) and the held frames go out, head first, with their own
stamps. A frame without the filament is not published (only its image).
/chain and /tracers are published reliable (every subscriber matches; a recorder loses nothing),
encoded by :func:`filament_lab_bags.cdr.serialize_pose_array` and published as bytes; the annotated
image
is sensor data.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from typing import Any

import cv2
import numpy as np
from filament_lab_bags import cdr, rosnode
from filament_lab_bags.contract import ARENA_TOPIC, CHAIN_TOPIC, TRACERS_TOPIC
from filament_lab_bags.params import Param
from filament_lab_bags.writer import chain_yaw
from geometry_msgs.msg import PoseArray
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Image
from std_msgs.msg import String

from .arena import ArenaNotFound, find_arena
from .config import load_config
from .video import FrameTracker, HeadHold, Tracked, _undistorter

IMAGE_TOPIC = "/tracker/image"


#: The tracker node's parameters: the node reference is made from these rows.
PARAMETERS = (
    Param(name="config", default="", required=True,
          description="The tracking YAML (the keys of filament-lab track)."),
    Param(name="source", default="0",
          description="A camera index (0), a video file or a stream URL."),
    Param(name="source_kind", default="auto", choices=("auto", "file", "live"),
          description="file: a recording, played once; live: a camera or stream, reopened "
                      "when lost; auto: a camera index or a URL with :// is live, else a file."),
    Param(name="fps", default=30.0, unit="frames/s", positive=True,
          description="Frame rate to poll at when the source does not report one."),
    Param(name="annotate", default=True, live=True,
          description="Publish the annotated image on /tracker/image."),
    Param(name="reconnect_max_s", default=8.0, unit="s", positive=True,
          description="Longest back-off between tries to reopen a lost live source."),
)


class TrackerNode(rosnode.FilamentNode):
    """Publishes the contract topics from a camera."""

    def __init__(self) -> None:
        super().__init__("tracker_node", PARAMETERS)  # before the camera is opened
        param = self.param
        from pathlib import Path

        self.config = load_config(Path(param["config"]))
        for note in self.config.notes:
            self.get_logger().info(note)
        self.source = param["source"]
        kind = param["source_kind"]
        self.is_file = kind == "file" or (
            kind == "auto" and not self.source.isdigit() and "://" not in self.source)
        self.done = False
        self.annotate = param["annotate"]
        self.backoff_max = param["reconnect_max_s"]
        fps_default = param["fps"]
        self.pub_chain = self.create_publisher(PoseArray, CHAIN_TOPIC, rosnode.FRAMES_OUT)
        self.pub_tracers = self.create_publisher(PoseArray, TRACERS_TOPIC, rosnode.FRAMES_OUT)
        self.pub_arena = self.create_publisher(String, ARENA_TOPIC, rosnode.LATCHED)
        self.pub_image = self.create_publisher(Image, IMAGE_TOPIC, qos_profile_sensor_data)
        self.capture: cv2.VideoCapture | None = None
        self.tracker: FrameTracker | None = None
        self.undistort: Callable[[np.ndarray], np.ndarray] | None = None
        self.hold: HeadHold | None = None
        self.arena_published = False
        self.backoff = 0.5
        self.retry_at = 0.0
        self.lost_logged = False
        self.notes_logged: set[str] = set()  # the tracker's notes already warned of, by name
        self.arena_logged = False
        self.frames = 0
        self.fps_default = fps_default
        if not self._open():  # said at once, not at the first tick (which a busy machine delays)
            if self.is_file:
                raise ValueError(f"source {self.source!r} cannot be opened (no such file, or "
                                 "not a video OpenCV reads); a camera or stream that may come "
                                 "later is source_kind:=live")
            self._lost("cannot open")
        self.fps = self._source_fps()
        self.timer = self.create_timer(1.0 / self.fps, self._tick)

    def _source_fps(self) -> float:
        """The frame rate the open source reports, else the ``fps`` parameter (frames/s)."""
        fps = self.capture.get(cv2.CAP_PROP_FPS) if self.capture is not None else 0
        return float(fps if fps and fps > 0 and math.isfinite(fps) else self.fps_default)

    def live_setters(self) -> dict[str, Callable[[Any], None]]:
        """``annotate``."""
        return {"annotate": self._set_annotate}

    def _set_annotate(self, annotate: bool) -> None:
        self.annotate = annotate

    def _open(self) -> bool:
        source = int(self.source) if self.source.isdigit() else self.source
        capture = cv2.VideoCapture(source)
        if not capture.isOpened():
            capture.release()
            return False
        self.capture = capture
        return True

    def _lost(self, why: str) -> None:
        if self.capture is not None:
            self.capture.release()
            self.capture = None
        if not self.lost_logged:
            self.get_logger().warning(f"source {self.source!r} lost ({why}); reconnecting")
            self.lost_logged = True
        self.retry_at = time.monotonic() + self.backoff
        self.backoff = min(self.backoff * 2, self.backoff_max)

    def _tick(self) -> None:
        if self.capture is None:
            if time.monotonic() < self.retry_at:
                return
            if not self._open():
                self._lost("cannot open")
                return
            self.get_logger().info(f"source {self.source!r} reconnected")
            self.lost_logged, self.backoff = False, 0.5
            fps = self._source_fps()
            if fps != self.fps and self.hold is None:  # no frame stamped at the old rate yet
                self.fps = fps
                self.timer.timer_period_ns = int(1e9 / fps)
        assert self.capture is not None  # opened above
        ok, frame = self.capture.read()
        if not ok and self.is_file:
            self.get_logger().info(f"source {self.source!r} ended after {self.frames} frame(s) "
                                   "tracked: done")
            self.capture.release()
            self.capture = None
            self.timer.cancel()
            if self.tracker is not None:
                self.tracker.finish()
                self._note_footprint()
            self.done = True
            return
        if not ok:
            self._lost("no frame")
            return
        if self.undistort is None:
            self.undistort = _undistorter(self.config, frame.shape[:2])
        frame = self.undistort(frame)
        detected = (self._calibrate(frame) if self.tracker is None
                    else self.tracker.detect(frame))
        self._note_footprint()
        if detected is None or self.tracker is None or self.hold is None:
            return  # no arena yet
        tracers_px, line_px = detected
        stamp = self.get_clock().now().nanoseconds
        if self.annotate and self.pub_image.get_subscription_count():
            self.pub_image.publish(_annotated(frame, tracers_px, line_px, stamp))
        self.frames += 1
        if line_px is None:
            return  # as offline: a frame without the filament is not a frame of the contract
        to_metres = self.tracker.calibration.to_metres
        ready = self.hold.push(Tracked(stamp, to_metres(tracers_px), to_metres(line_px)))
        if ready and not self.arena_published and self.hold.arena is not None:
            self.pub_arena.publish(String(data=self.hold.arena.to_json()))
            self.arena_published = True
        for t in ready:
            self.pub_tracers.publish(cdr.serialize_pose_array(t.stamp_ns, t.tracers_m))
            self.pub_chain.publish(cdr.serialize_pose_array(t.stamp_ns, t.beads_m,
                                                            chain_yaw(t.beads_m)))

    def _calibrate(self, frame: np.ndarray) -> tuple | None:
        """Find the arena and return the frame's detections (None: no arena yet)."""
        try:
            calibration = find_arena(frame, self.config.arena_diameter_m)
        except ArenaNotFound as err:
            if not self.arena_logged:
                self.get_logger().error(f"{err}; retrying on the next frames")
                self.arena_logged = True
            return None
        self.tracker = FrameTracker(self.config, calibration, frame.shape[:2])
        self.hold = HeadHold(self.config, calibration, source=self.source, fps=self.fps)
        self.get_logger().info(f"arena found: {calibration.metres_per_px * 1e3:.3f} mm/px; "
                               "/arena follows once the head is known")
        detected = self.tracker.detect(frame)
        self._note_footprint()
        return detected

    def _note_footprint(self) -> None:
        """Warn once of each note the tracker has: the tracer footprint's, the filament body's."""
        for name in ("footprint_note", "body_note", "tracers_note"):
            note = getattr(self.tracker, name, None)
            if note and name not in self.notes_logged:
                self.get_logger().warning(note)
                self.notes_logged.add(name)


def _annotated(frame: np.ndarray, tracers_px: np.ndarray, line_px: np.ndarray | None,
               stamp: int) -> Image:
    image = frame.copy()
    for x, y in tracers_px:
        cv2.circle(image, (int(x), int(y)), 4, (0, 0, 255), 1)
    if line_px is not None:
        cv2.polylines(image, [line_px.astype(np.int32)], False, (0, 255, 0), 2)
    msg = Image()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
    msg.header.frame_id = "camera"
    msg.height, msg.width = image.shape[:2]
    msg.encoding, msg.step = "bgr8", image.shape[1] * 3
    msg.data = image.tobytes()
    return msg


def main(args: list[str] | None = None) -> int:
    """Console script and ``ros2 run filament_lab_tracker tracker_node``."""
    return rosnode.run("tracker_node", TrackerNode, args)


if __name__ == "__main__":
    sys.exit(main())
