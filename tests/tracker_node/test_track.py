"""`filament-lab track` on synthetic videos of known truth (tests/render_arena.py).

Thresholds a user would accept, stated in the README: arena centre within 1 px and scale
within 1 %; tracer recall ≥ 98 % with mean position error ≤ 3 % of a tracer diameter; cluster
sizes exact; midline within a quarter of a bot width on average; head first in every frame.
"""

import json

import cv2
import numpy as np
import pytest
import yaml
from analysis.clusters import Clusters
from bags.reader import BagFrames
from render_arena import render
from support import assert_one_line_error
from tracker_node.arena import find_arena


@pytest.fixture(scope="module")
def tracked(tmp_path_factory):
    from support import run_cli

    work = tmp_path_factory.mktemp("track")
    truth = render(work / "robot.avi", n_frames=40)
    (work / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    proc = run_cli("track", work / "robot.avi", "--config", work / "robot.yaml", "--out",
                   work / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    return truth, list(BagFrames(work / "bag")), work


def _truth_m(truth, points_px):
    p = np.asarray(points_px, dtype=float)
    return np.column_stack([(p[:, 0] - truth.centre_px[0]) * truth.metres_per_px,
                            -(p[:, 1] - truth.centre_px[1]) * truth.metres_per_px])


@pytest.mark.parametrize("kind", ["robot", "worm"])
def test_arena_is_found_and_calibrated(tmp_path, kind):
    """The arena's inner edge gives the centre and the scale. Measured: centre within 0.02 px,
    scale within 0.01 % of the wall as drawn (asserted 0.1 px and 0.1 %). A wall drawn with
    OpenCV's thick circle has its inner edge 0.9 px inside the nominal radius, and the scale
    then came out 0.26 % off: the tolerance is set to catch that."""
    from render_arena import render_worm

    truth = (render if kind == "robot" else render_worm)(tmp_path / "v.avi", n_frames=1)
    frame = cv2.VideoCapture(str(tmp_path / "v.avi")).read()[1]
    calibration = find_arena(frame, truth.config["arena_diameter_m"])
    assert np.hypot(*(np.array(calibration.centre_px) - truth.centre_px)) < 0.1
    assert calibration.metres_per_px == pytest.approx(truth.metres_per_px, rel=1e-3)


def test_tracers_recall_position_and_clusters(tracked):
    truth, frames, _ = tracked
    d = 0.020
    true_m = _truth_m(truth, truth.tracers_px)
    for frame in frames:
        dist = np.hypot(*(frame.tracers[:, None] - true_m[None]).transpose(2, 0, 1))
        recall = (dist.min(axis=0) < d / 2).mean()
        assert recall >= 0.98
        # Measured: 0.13 px = 0.22 mm (1.1 % of d) on average over the frames.
        assert dist.min(axis=1).mean() <= 0.03 * d
        sizes = sorted(Clusters(d).compute(frame.tracers).sizes.tolist())
        assert sizes == sorted(truth.cluster_sizes)


def test_midline_error_and_head_first(tracked):
    truth, frames, _ = tracked
    assert len(frames) >= len(truth.beads_px) - 1
    width = 0.045
    for frame in frames:
        k = int(round(frame.stamp_ns * 20 / 1e9))
        true = _truth_m(truth, truth.beads_px[k])
        assert frame.beads.shape == true.shape
        assert np.hypot(*(frame.beads - true).T).mean() <= 0.25 * width
        assert np.hypot(*(frame.beads[0] - true[0])) < np.hypot(*(frame.beads[0] - true[-1]))


def test_the_tracked_bag_reprocesses(tracked, cli):
    truth, _, work = tracked
    proc = cli("reprocess", work / "bag", "--out", work / "rep", "--quiet", "--no-report")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((work / "rep" / "summary.json").read_text())
    assert summary["system"] == "robot" and summary["n_tracers"] == len(truth.tracers_px)
    assert summary["arena"]["camera"]["metres_per_px"] == pytest.approx(truth.metres_per_px,
                                                                        rel=0.01)


def test_bad_input(cli, tmp_path):
    good = render(tmp_path / "v.avi", n_frames=2).config
    (tmp_path / "ok.yaml").write_text(yaml.safe_dump(good))
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump({k: v for k, v in good.items()
                                                      if k != "chain_hsv"}))
    assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "bad.yaml",
                              "--out", tmp_path / "b"), "missing keys chain_hsv")
    (tmp_path / "junk.avi").write_text("not a video")
    assert_one_line_error(cli("track", tmp_path / "junk.avi", "--config", tmp_path / "ok.yaml",
                              "--out", tmp_path / "b"), "junk.avi")
    assert_one_line_error(cli("track", tmp_path / "none.avi", "--config", tmp_path / "ok.yaml",
                              "--out", tmp_path / "b"), "no such video")
    blank = cv2.VideoWriter(str(tmp_path / "blank.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 20,
                            (320, 240))
    for _ in range(3):
        blank.write(np.full((240, 320, 3), 200, np.uint8))
    blank.release()
    proc = cli("track", tmp_path / "blank.avi", "--config", tmp_path / "ok.yaml", "--out",
               tmp_path / "b")
    assert_one_line_error(proc, "no arena circle")
    assert (tmp_path / "b.arena-detection.png").is_file() and not (tmp_path / "b").exists()


def test_self_touching_worm(cli, tmp_path):
    """A worm slides along a track into a ring slightly longer than itself and keeps turning:
    from frame 16 of 40 its mask is a closed ring with no pattern along the body, so the
    hidden ends come from the speed along the body measured before (and the midline's own
    feedback). Measured: mean error at most 0.29 width, growing by about 0.01 width per frame
    of contact (24 frames here); the head stays first."""
    from render_arena import render_worm

    truth = render_worm(tmp_path / "worm.avi", n_frames=40, curl=True)
    (tmp_path / "worm.yaml").write_text(yaml.safe_dump(truth.config))
    proc = cli("track", tmp_path / "worm.avi", "--config", tmp_path / "worm.yaml", "--out",
               tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    errors = []
    for frame in BagFrames(tmp_path / "bag"):
        k = int(round(frame.stamp_ns * 20 / 1e9))
        true = _truth_m(truth, truth.beads_px[k])
        errors.append(np.hypot(*(frame.beads - true).T).mean() / 0.0008)
        # In a closed ring head and tail nearly meet: head first means the order, not the end.
        assert errors[-1] < np.hypot(*(frame.beads[::-1] - true).T).mean() / 0.0008
    assert len(errors) >= 38 and max(errors) <= 0.35, np.round(errors, 2)


def test_worm_mode(cli, tmp_path):
    """The paper's worm setup: 35 mm dish, 0.7 mm grains, a thin dark worm, its own config."""
    from render_arena import render_worm

    truth = render_worm(tmp_path / "worm.avi", n_frames=30)
    (tmp_path / "worm.yaml").write_text(yaml.safe_dump(truth.config))
    proc = cli("track", tmp_path / "worm.avi", "--config", tmp_path / "worm.yaml", "--out",
               tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    frames = list(BagFrames(tmp_path / "bag"))
    true_grains = _truth_m(truth, truth.tracers_px)
    for frame in frames:
        dist = np.hypot(*(frame.tracers[:, None] - true_grains[None]).transpose(2, 0, 1))
        assert (dist.min(axis=0) < 0.00035).mean() >= 0.98
        # Measured: 0.24 px = 12 µm (1.6 % of d) on average over the frames.
        assert dist.min(axis=1).mean() <= 0.03 * 0.0007
        assert sorted(Clusters(0.0007).compute(frame.tracers).sizes.tolist()) == sorted(
            truth.cluster_sizes)
        k = int(round(frame.stamp_ns * 20 / 1e9))
        true = _truth_m(truth, truth.beads_px[k])
        assert np.hypot(*(frame.beads - true).T).mean() <= 0.25 * 0.0008
        assert np.hypot(*(frame.beads[0] - true[0])) < np.hypot(*(frame.beads[0] - true[-1]))


@pytest.mark.parametrize("n_frames", [40, 60])
def test_self_touching_filament(cli, tmp_path, n_frames):
    """The chain curls until its head touches its tail and stays touching for the last 40 % of
    the video: the mask is then a closed ring that hides both ends. The midline follows the
    body head first through every frame: the previous midline slid along itself by the
    measured slide of the pattern of bots and gaps, snapped sideways onto the skeleton.
    Measured: the worst frame's mean error 0.148 width (40 frames) and 0.177 width (60 frames);
    asserted ≤ 0.20. Before the hidden ends were predicted: 0.7 and 2.2 widths at the end."""
    truth = render(tmp_path / "curl.avi", n_frames=n_frames, curl=True, n_bots=10)
    config = {**truth.config, "n_beads": 10}
    (tmp_path / "curl.yaml").write_text(yaml.safe_dump(config))
    proc = cli("track", tmp_path / "curl.avi", "--config", tmp_path / "curl.yaml", "--out",
               tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    frames = list(BagFrames(tmp_path / "bag"))
    assert len(frames) >= n_frames - 2
    errors = []
    for frame in frames:
        k = int(round(frame.stamp_ns * 20 / 1e9))
        true = _truth_m(truth, truth.beads_px[k])
        errors.append(np.hypot(*(frame.beads - true).T).mean() / 0.045)
        assert np.hypot(*(frame.beads[0] - true[0])) < np.hypot(*(frame.beads[0] - true[-1]))
    assert max(errors) <= 0.20, np.round(errors, 2)
