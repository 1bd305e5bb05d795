"""tracker_node/video.py's FrameTracker checks of the filament against the configuration, on
frames of tests/render_arena.py (the tracking itself: tests/tracker_node/test_track.py)."""

import cv2
import pytest
from filament_lab_tracker import video
from filament_lab_tracker.arena import find_arena
from filament_lab_tracker.config import TrackConfig
from render_arena import render


def _frames(path, n):
    capture = cv2.VideoCapture(str(path))
    frames = [capture.read()[1] for _ in range(n)]
    capture.release()
    return frames


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    """12 frames of the robot arena; in the first, only the head bot is in view (the others
    painted over with the floor), as when a chain enters the camera's field."""
    path = tmp_path_factory.mktemp("video") / "v.avi"
    truth = render(path, n_frames=12)
    frames = _frames(path, 12)
    bot_px = 0.045 / truth.metres_per_px
    for x, y in truth.beads_px[0][1:]:
        cv2.circle(frames[0], (int(round(x)), int(round(y))), int(bot_px * 0.7),
                   tuple(int(v) for v in frames[0][int(y), int(x + 2 * bot_px)]), -1)
    return truth, frames


def _track(frames, config):
    tracker = video.FrameTracker(config, find_arena(frames[1], config.arena_diameter_m),
                                 frames[0].shape[:2])
    lines = [tracker.detect(frame)[1] for frame in frames]
    tracker.finish()
    return tracker, lines


def test_one_bot_in_the_first_frame_is_no_reason_to_doubt_the_configuration(scene, monkeypatch):
    """An outside read: "the filament is about 467 mm wide … check the configuration's units"
    from frame 0 alone. The median over the first frames with a midline decides instead."""
    truth, frames = scene
    config = TrackConfig.from_dict(truth.config)
    tracker, lines = _track(frames, config)
    assert lines[0] is not None  # the lone bot gives a (short) midline
    assert tracker.body_note is None
    monkeypatch.setattr(video, "BODY_FRAMES", 1)  # the old rule: the first frame decides
    assert "mm wide" in _track(frames, config)[0].body_note


def test_a_width_in_the_wrong_unit_is_said_once_with_its_frames(scene):
    truth, frames = scene
    config = TrackConfig.from_dict({**truth.config, "bead_diameter_m": 0.45})
    note = _track(frames[1:], config)[0].body_note
    assert note.startswith("the filament is about ") and "the median over 10 frames" in note
    assert note.endswith("not the configured bead_diameter_m 450 mm (check the configuration's "
                         "units)")


def test_a_short_video_is_checked_at_its_end(scene):
    truth, frames = scene
    config = TrackConfig.from_dict({**truth.config, "bead_diameter_m": 0.45})
    assert "the median over 3 frames" in _track(frames[1:4], config)[0].body_note
