"""Tracking throughput on one core, decoding included, at 1000×1000 and 1920×1080.

The video comes from the synthetic renderer of the tests (tests/render_arena.py): a robot arena
with 39 tracers (some touching) and a filament of 8 bots, MJPG-compressed. filament-lab's
FrameTracker (segmentation, tracer splitting, midline) is timed from decoding to detections;
trackpy's ``locate`` (bench/requirements.txt) finds the tracers alone on the same decoded,
grey frames for comparison. OpenCV is held to one thread. Target: at least 60 frames/s at
1000×1000.
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings
from pathlib import Path

import cv2

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from render_arena import render  # noqa: E402
from tracker_node.arena import find_arena  # noqa: E402
from tracker_node.config import TrackConfig  # noqa: E402
from tracker_node.video import FrameTracker  # noqa: E402

FRAMES = 120


def ours(video: Path, config: TrackConfig) -> float:
    capture = cv2.VideoCapture(str(video))
    ok, frame = capture.read()
    tracker = FrameTracker(config, find_arena(frame, config.arena_diameter_m), frame.shape[:2])
    start, count = time.perf_counter(), 0
    while ok:
        tracker.detect(frame)
        count += 1
        ok, frame = capture.read()
    return count / (time.perf_counter() - start)


def trackpy_rate(video: Path, diameter_px: int) -> float | None:
    try:
        import trackpy
    except ImportError:
        return None
    trackpy.quiet()
    capture = cv2.VideoCapture(str(video))
    start, count = time.perf_counter(), 0
    ok, frame = capture.read()
    while ok and count < 30:
        gray = 255 - cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)  # dark tracers as bright features
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            trackpy.locate(gray, diameter_px | 1, minmass=2000)
        count += 1
        ok, frame = capture.read()
    return count / (time.perf_counter() - start)


def main() -> int:
    cv2.setNumThreads(1)
    with tempfile.TemporaryDirectory() as tmp:
        for size in ((1000, 1000), (1920, 1080)):
            video = Path(tmp) / f"{size[0]}x{size[1]}.avi"
            truth = render(video, n_frames=FRAMES, size=size)
            config = TrackConfig.from_dict(truth.config)
            rate = max(ours(video, config) for _ in range(2))
            d_px = int(round(0.020 / truth.metres_per_px))
            theirs = trackpy_rate(video, d_px)
            other = (f"trackpy.locate (tracers only) {theirs:6.1f} frames/s, ratio "
                     f"{rate / theirs:4.1f}x" if theirs else "trackpy not installed")
            print(f"{size[0]}x{size[1]}: filament-lab {rate:6.1f} frames/s (decoding "
                  f"included); {other}" + ("  (target >= 60)" if size == (1000, 1000) else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
