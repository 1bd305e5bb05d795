"""ROS 2 node: a camera, file or stream becomes /chain, /tracers, /arena and an annotated image.

A thin adapter over :class:`tracker_node.video.FrameTracker`. Parameters:
- ``config``: tracking YAML (required; the keys of ``filament-lab track``);
- ``source``: a camera index (``0``), a file or a stream URL;
- ``fps``: frame rate to poll at when the source does not say (default 30);
- ``annotate``: publish ``/tracker/image`` (default true).

A source that fails (a camera unplugged, a stream dropped, a file at its end) is reopened with
exponential back-off up to ``reconnect_max_s``; the node keeps running and logs each loss and
recovery once. /arena is published transient-local when the arena circle is first found.
/chain and /tracers are published reliable (every subscriber matches; a recorder loses nothing),
encoded by :func:`bags.cdr.serialize_pose_array` and published as bytes; the annotated image
is sensor data.
"""

from __future__ import annotations

import sys
import time

import cv2
import numpy as np
from bags import cdr, rosnode
from bags.contract import ARENA_TOPIC, CHAIN_TOPIC, TRACERS_TOPIC, Arena
from bags.writer import chain_yaw
from geometry_msgs.msg import PoseArray
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Image
from std_msgs.msg import String

from .arena import ArenaNotFound, find_arena
from .config import load_config
from .video import FrameTracker, HeadFirst, _undistorter

IMAGE_TOPIC = "/tracker/image"


class TrackerNode(Node):
    """Publishes the contract topics from a camera."""

    def __init__(self) -> None:
        super().__init__("tracker_node")
        self.declare_parameter("config", "")
        self.declare_parameter("source", "0")
        self.declare_parameter("fps", 30.0)
        self.declare_parameter("annotate", True)
        self.declare_parameter("reconnect_max_s", 8.0)
        path = self.get_parameter("config").value
        if not path:
            raise ValueError("parameter 'config' (tracking YAML) is required")
        from pathlib import Path

        self.config = load_config(Path(path))
        self.source = str(self.get_parameter("source").value)
        self.annotate = bool(self.get_parameter("annotate").value)
        self.backoff_max = float(self.get_parameter("reconnect_max_s").value)
        self.pub_chain = self.create_publisher(PoseArray, CHAIN_TOPIC, rosnode.FRAMES_OUT)
        self.pub_tracers = self.create_publisher(PoseArray, TRACERS_TOPIC, rosnode.FRAMES_OUT)
        self.pub_arena = self.create_publisher(String, ARENA_TOPIC, rosnode.LATCHED)
        self.pub_image = self.create_publisher(Image, IMAGE_TOPIC, qos_profile_sensor_data)
        self.capture: cv2.VideoCapture | None = None
        self.tracker: FrameTracker | None = None
        self.undistort = None
        self.head = HeadFirst(self.config.bead_diameter_m)
        self.backoff = 0.5
        self.retry_at = 0.0
        self.lost_logged = False
        self.arena_logged = False
        self.frames = 0
        self._open()
        fps = self.capture.get(cv2.CAP_PROP_FPS) if self.capture is not None else 0
        period = 1.0 / (fps if fps and fps > 0 else float(self.get_parameter("fps").value))
        self.timer = self.create_timer(period, self._tick)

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
        ok, frame = self.capture.read()
        if not ok:
            self._lost("no frame")
            return
        if self.undistort is None:
            self.undistort = _undistorter(self.config, frame.shape[:2])
        frame = self.undistort(frame)
        if self.tracker is None:
            detected = self._calibrate(frame)
            if detected is None:
                return
        else:
            detected = self.tracker.detect(frame)
        tracers_px, line_px = detected
        stamp = self.get_clock().now().nanoseconds
        calibration = self.tracker.calibration
        tracers = calibration.to_metres(tracers_px)
        self.pub_tracers.publish(cdr.serialize_pose_array(stamp, tracers))
        if line_px is not None:
            beads = self.head(calibration.to_metres(line_px))
            self.pub_chain.publish(cdr.serialize_pose_array(stamp, beads, chain_yaw(beads)))
        if self.annotate and self.pub_image.get_subscription_count():
            self.pub_image.publish(_annotated(frame, tracers_px, line_px, stamp))
        self.frames += 1

    def _calibrate(self, frame: np.ndarray) -> tuple | None:
        """Find the arena, publish /arena, and return the frame's detections (None: no arena)."""
        try:
            calibration = find_arena(frame, self.config.arena_diameter_m)
        except ArenaNotFound as err:
            if not self.arena_logged:
                self.get_logger().error(f"{err}; retrying on the next frames")
                self.arena_logged = True
            return None
        self.tracker = FrameTracker(self.config, calibration, frame.shape[:2])
        detected = self.tracker.detect(frame)
        tracers_px = detected[0]
        c = self.config
        arena = Arena(system=c.system, arena_diameter_m=c.arena_diameter_m,
                      tracer_diameter_m=c.tracer_diameter_m, n_tracers=len(tracers_px),
                      bead_diameter_m=c.bead_diameter_m, n_beads=c.n_beads,
                      contour_length_m=float(c.extra.get("contour_length_m",
                                                         (c.n_beads - 1) * c.bead_diameter_m)),
                      extra={**c.extra, "source": self.source,
                             "camera": {"centre_px": list(calibration.centre_px),
                                        "radius_px": calibration.radius_px,
                                        "metres_per_px": calibration.metres_per_px}})
        self.pub_arena.publish(String(data=arena.to_json()))
        self.get_logger().info(f"arena found: {calibration.metres_per_px * 1e3:.3f} mm/px")
        return detected


def _annotated(frame: np.ndarray, tracers_px: np.ndarray, line_px, stamp: int) -> Image:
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
    """Console script and ``ros2 run tracker_node tracker_node``."""
    return rosnode.run("tracker_node", TrackerNode, args)


if __name__ == "__main__":
    sys.exit(main())
