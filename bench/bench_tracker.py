"""Tracking throughput on one core, decoding included, at 1000×1000 and 1920×1080.

The video comes from the synthetic renderer of the tests (tests/render_arena.py): a robot arena
with 39 tracers (some touching) and a filament of 8 bots, MJPG-compressed. filament-lab's
FrameTracker (segmentation, tracer splitting, midline) is timed from decoding to detections;
trackpy's ``locate`` (bench/requirements.txt) finds the tracers alone on the same decoded,
grey frames for comparison. Both are timed warm (the first frame, which compiles trackpy's numba
code, outside the timer), on the same first 40 frames, best of two passes; filament-lab is also
timed over all 120 frames. OpenCV is held to one thread. Target: at least 100 frames/s at
1000×1000 (issue 12; decoding alone runs at 300 frames/s here).

A second video comes from the second renderer (tests/render_camera.py): 160 and 600 square
tracers in compact clusters of up to 8, pushed by a chain of 10 bots, 1000×1000, the same
timing. Decoding alone is timed beside it.
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from filament_lab_tracker.arena import find_arena
from filament_lab_tracker.config import TrackConfig
from filament_lab_tracker.video import FrameTracker
from render_arena import render
from render_camera import Scene, variant
from render_camera import render as render_camera

FRAMES, COMPARED = 120, 40


def _rate(video: Path, per_frame: Callable[[np.ndarray], object], limit: int) -> float:
    """Frames/s of decoding + ``per_frame`` over the first ``limit`` frames after the first,
    which warms up (JIT compilation, caches) outside the timer."""
    capture = cv2.VideoCapture(str(video))
    ok, frame = capture.read()
    per_frame(frame)
    start, count = time.perf_counter(), 0
    ok, frame = capture.read()
    while ok and count < limit:
        per_frame(frame)
        count += 1
        ok, frame = capture.read()
    return count / (time.perf_counter() - start)


def ours(video: Path, config: TrackConfig, limit: int) -> float:
    capture = cv2.VideoCapture(str(video))
    ok, frame = capture.read()
    tracker = FrameTracker(config, find_arena(frame, config.arena_diameter_m), frame.shape[:2])
    return _rate(video, tracker.detect, limit)


def trackpy_rate(video: Path, diameter_px: int, limit: int) -> float | None:
    try:
        import trackpy
    except ImportError:
        return None
    trackpy.quiet()

    def locate(frame: np.ndarray) -> None:
        gray = 255 - cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)  # dark tracers as bright features
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            trackpy.locate(gray, diameter_px | 1, minmass=2000)

    return _rate(video, locate, limit)


def main() -> int:
    cv2.setNumThreads(1)
    with tempfile.TemporaryDirectory() as tmp:
        for size in ((1000, 1000), (1920, 1080)):
            video = Path(tmp) / f"{size[0]}x{size[1]}.avi"
            truth = render(video, n_frames=FRAMES, size=size)
            config = TrackConfig.from_dict(truth.config)
            rate = max(ours(video, config, FRAMES) for _ in range(2))
            d_px = int(round(0.020 / truth.metres_per_px))
            pair = [(ours(video, config, COMPARED), trackpy_rate(video, d_px, COMPARED))
                    for _ in range(2)]
            mine, theirs = max(p[0] for p in pair), max(p[1] or 0.0 for p in pair)
            other = (f"on the first {COMPARED} frames, both warm, best of two: "
                     f"filament-lab {mine:6.1f}, trackpy.locate (tracers only) {theirs:6.1f} "
                     f"frames/s, ratio {mine / theirs:4.1f}x" if theirs else
                     "trackpy not installed")
            print(f"{size[0]}x{size[1]}: filament-lab {rate:6.1f} frames/s (decoding "
                  f"included); {other}" + ("  (target >= 100)" if size == (1000, 1000) else ""))
        for n, d in ((160, 0.020), (600, 0.015)):
            video = Path(tmp) / f"camera{n}.avi"
            scene = variant(Scene(oversample=2), size_px=1000, n_tracers=n, tracer_diameter_m=d)
            truth = render_camera(video, scene, n_frames=COMPARED + 1)
            config = TrackConfig.from_dict(truth.config)
            rate = max(ours(video, config, COMPARED) for _ in range(2))
            decode = max(_rate(video, lambda frame: None, COMPARED) for _ in range(2))
            d_px = int(round(d / (scene.arena_diameter_m / (scene.fill * scene.size_px))))
            theirs = max(trackpy_rate(video, d_px, COMPARED) or 0.0 for _ in range(2))
            vs = (f", trackpy.locate (tracers only) {theirs:6.1f} frames/s, ratio "
                  f"{rate / theirs:4.1f}x" if theirs else "")
            print(f"second renderer, {n} tracers, 1000x1000: filament-lab {rate:6.1f} frames/s "
                  f"(decoding included; decoding alone {decode:6.1f}){vs}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
