"""tracker_node/config.py: what a tracking configuration accepts, and how it reads it."""

import pytest
import yaml
from filament_lab_bags.reader import BagFrames
from filament_lab_tracker.config import TrackConfig, TrackConfigError
from render_arena import render
from support import run_cli

BASE = {"system": "robot", "arena_diameter_m": 1.2, "tracer_diameter_m": 0.02,
        "bead_diameter_m": 0.045, "n_beads": 4,
        "chain_hsv": [[95, 120, 80], [125, 255, 255]], "tracer_hsv": [[0, 0, 0], [179, 255, 90]]}


def test_an_upper_hue_of_180_is_read_as_179_and_said():
    """OpenCV tutorials and lab scripts write the top hue as 180; cv2.inRange takes it and it
    selects the same pixels as 179 (hue 180 does not occur in an 8-bit image)."""
    written = TrackConfig.from_dict({**BASE, "tracer_hsv": [[0, 0, 0], [180, 255, 90]]})
    assert written == TrackConfig.from_dict(BASE)
    assert written.tracer_hsv == ((0, 0, 0), (179, 255, 90))
    assert written.notes == ("tracer_hsv: an upper hue of 180 (as OpenCV tutorials write it) is "
                             "read as 179, OpenCV's top hue: the same pixels",)
    assert TrackConfig.from_dict(BASE).notes == ()


@pytest.mark.parametrize("bounds", [[[0, 0, 0], [181, 255, 90]], [[180, 0, 0], [180, 255, 90]],
                                    [[0, 0, 0], [179, 256, 90]]])
def test_hues_beyond_the_top_are_refused(bounds):
    with pytest.raises(TrackConfigError, match=r"h 0–179 \(180 as an upper bound\)"):
        TrackConfig.from_dict({**BASE, "tracer_hsv": bounds})


def test_track_with_hue_180_gives_the_bag_of_hue_179(tmp_path):
    """Through the command line on a rendered video: the note on stderr, and a bag whose frames
    equal those tracked with 179."""
    truth = render(tmp_path / "v.avi", n_frames=6)
    bags = {}
    for top in (179, 180):
        config = dict(truth.config)
        config["chain_hsv"] = [list(config["chain_hsv"][0]), [top, *config["chain_hsv"][1][1:]]]
        (tmp_path / f"{top}.yaml").write_text(yaml.safe_dump(config))
        proc = run_cli("track", tmp_path / "v.avi", "--config", tmp_path / f"{top}.yaml",
                       "--out", tmp_path / f"bag{top}", "--quiet")
        assert proc.returncode == 0, proc.stderr
        noted = "filament-lab track: note: chain_hsv: an upper hue of 180" in proc.stderr
        assert noted is (top == 180), proc.stderr
        bags[top] = list(BagFrames(tmp_path / f"bag{top}"))
    assert len(bags[179]) == len(bags[180]) == 6
    for a, b in zip(bags[179], bags[180]):
        assert (a.beads == b.beads).all() and (a.tracers == b.tracers).all()
