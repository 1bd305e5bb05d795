"""`filament-lab track` on synthetic videos of known truth (tests/render_arena.py).

The README's table: arena centre and scale, tracer recall and position error, cluster sizes,
midline error and head first, for the robot arena and the worm dish. ``measure`` computes them,
the tests hold them to about twice the measured values, and running this file prints them.
"""

import json

import cv2
import numpy as np
import pytest
import yaml
from filament_lab_analysis.clusters import Clusters
from filament_lab_bags.reader import BagFrames
from filament_lab_tracker.arena import find_arena
from render_arena import render
from support import assert_one_line_error

#: The two arenas of the README's table: renderer, tracer and filament width (m), frames.
SCENES = {"robot": ("render", 0.020, 0.045, 40), "worm": ("render_worm", 0.0007, 0.0008, 30)}


def _track(kind, work):
    """Render the scene, track it with the CLI; the truth and the bag's frames."""
    import render_arena
    from support import run_cli

    renderer, _, _, n_frames = SCENES[kind]
    truth = getattr(render_arena, renderer)(work / f"{kind}.avi", n_frames=n_frames)
    (work / f"{kind}.yaml").write_text(yaml.safe_dump(truth.config))
    proc = run_cli("track", work / f"{kind}.avi", "--config", work / f"{kind}.yaml", "--out",
                   work / f"{kind}-bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    return truth, list(BagFrames(work / f"{kind}-bag"))


def _truth_m(truth, points_px):
    p = np.asarray(points_px, dtype=float)
    return np.column_stack([(p[:, 0] - truth.centre_px[0]) * truth.metres_per_px,
                            -(p[:, 1] - truth.centre_px[1]) * truth.metres_per_px])


def measure(kind, truth, frames, video):
    """The README table's quantities for one tracked scene: the arena's centre error (px) and
    scale error (relative) on the first frame; over the frames the worst tracer recall, the
    mean tracer position error over d, the fraction of frames with exact cluster sizes, the
    mean midline error over the width, and the fraction of frames with the head first."""
    _, d, width, _ = SCENES[kind]
    calibration = find_arena(cv2.VideoCapture(str(video)).read()[1],
                             truth.config["arena_diameter_m"])
    true_tracers = _truth_m(truth, truth.tracers_px)
    recall, error, exact, midline, head = [], [], [], [], []
    for frame in frames:
        dist = np.hypot(*(frame.tracers[:, None] - true_tracers[None]).transpose(2, 0, 1))
        recall.append((dist.min(axis=0) < d / 2).mean())
        error.append(dist.min(axis=1).mean() / d)
        exact.append(sorted(Clusters(d).compute(frame.tracers).sizes.tolist())
                     == sorted(truth.cluster_sizes))
        true = _truth_m(truth, truth.beads_px[int(round(frame.stamp_ns * 20 / 1e9))])
        assert frame.beads.shape == true.shape
        midline.append(np.hypot(*(frame.beads - true).T).mean() / width)
        head.append(np.hypot(*(frame.beads[0] - true[0]))
                    < np.hypot(*(frame.beads[0] - true[-1])))
    return {"centre_px": float(np.hypot(*(np.array(calibration.centre_px) - truth.centre_px))),
            "scale_rel": abs(calibration.metres_per_px / truth.metres_per_px - 1),
            "recall_min": min(recall), "error_over_d": float(np.mean(error)),
            "error_px": float(np.mean(error)) * d / truth.metres_per_px,
            "exact_frames": float(np.mean(exact)), "midline_over_width": float(np.mean(midline)),
            "midline_px": float(np.mean(midline)) * width / truth.metres_per_px,
            "error_mm": float(np.mean(error)) * d * 1e3,
            "head_first_frames": float(np.mean(head)), "frames": len(frames)}


@pytest.fixture(scope="module", params=list(SCENES))
def tracked(request, tmp_path_factory):
    work = tmp_path_factory.mktemp("track")
    truth, frames = _track(request.param, work)
    return request.param, truth, frames, work


def test_the_readme_table(tracked):
    """The README's table, robot arena and worm dish (measured: centre 0.01 px, scale 0.01 %,
    recall 100 %, tracer error 1.3 and 1.6 % of d, clusters exact, midline 4.6 and 9.7 % of the
    width, head first in every frame; `PYTHONPATH=tests .venv/bin/python
    tests/tracker_node/test_track.py` prints them). The thresholds are 1.5–3× those."""
    kind, truth, frames, work = tracked
    got = measure(kind, truth, frames, work / f"{kind}.avi")
    assert got["frames"] >= SCENES[kind][3] - 1, got
    assert got["centre_px"] < 0.03 and got["scale_rel"] < 3e-4, got
    assert got["recall_min"] >= 0.98 and got["exact_frames"] == 1.0, got
    assert got["error_over_d"] <= 0.025, got
    assert got["midline_over_width"] <= 0.15 and got["head_first_frames"] == 1.0, got


@pytest.mark.parametrize("kind", ["robot", "worm"])
def test_a_wall_drawn_thick_is_caught(tmp_path, kind):
    """The arena found on the first frame alone, as the tracker does: centre within 0.05 px,
    scale within 0.05 %. The same frame with its wall drawn by OpenCV's thick ``circle`` at the
    same nominal radius (how the renderers drew it once) is outside that tolerance: the ring's
    inner edge lies inside the nominal radius, and the tracker finds the edge where it is."""
    from render_arena import render_worm

    truth = (render if kind == "robot" else render_worm)(tmp_path / "v.avi", n_frames=1)
    frame = cv2.VideoCapture(str(tmp_path / "v.avi")).read()[1]
    calibration = find_arena(frame, truth.config["arena_diameter_m"])
    assert np.hypot(*(np.array(calibration.centre_px) - truth.centre_px)) < 0.05
    assert calibration.metres_per_px == pytest.approx(truth.metres_per_px, rel=5e-4)
    thick, grey = (18, 60) if kind == "robot" else (12, 90)
    old = frame.copy()
    centre = tuple(int(round(c)) for c in truth.centre_px)
    cv2.circle(old, centre, int(round(truth.radius_px + thick / 2)), (grey,) * 3, thick,
               lineType=cv2.LINE_AA)
    found = find_arena(old, truth.config["arena_diameter_m"]).metres_per_px
    off = found / truth.metres_per_px - 1
    print(f"{kind}: a wall drawn thick reads the scale {off * 100:+.2f} %")
    assert abs(off) > 5e-4


def test_the_tracked_bag_reprocesses(tracked, cli):
    kind, truth, _, work = tracked
    proc = cli("reprocess", work / f"{kind}-bag", "--out", work / "rep", "--quiet", "--no-report")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((work / "rep" / "summary.json").read_text())
    assert summary["system"] == kind and summary["n_tracers"] == len(truth.tracers_px)
    assert summary["arena"]["camera"]["metres_per_px"] == pytest.approx(truth.metres_per_px,
                                                                        rel=0.01)


def test_bad_input(cli_here, tmp_path):
    good = render(tmp_path / "v.avi", n_frames=2).config
    (tmp_path / "ok.yaml").write_text(yaml.safe_dump(good))
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump({k: v for k, v in good.items()
                                                      if k != "chain_hsv"}))
    assert_one_line_error(cli_here("track", tmp_path / "v.avi", "--config", tmp_path / "bad.yaml",
                              "--out", tmp_path / "b"), "missing keys chain_hsv")
    (tmp_path / "junk.avi").write_text("not a video")
    assert_one_line_error(cli_here("track", tmp_path / "junk.avi", "--config", tmp_path / "ok.yaml",
                              "--out", tmp_path / "b"), "junk.avi")
    assert_one_line_error(cli_here("track", tmp_path / "none.avi", "--config", tmp_path / "ok.yaml",
                              "--out", tmp_path / "b"), "no such video")
    blank = cv2.VideoWriter(str(tmp_path / "blank.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 20,
                            (320, 240))
    for _ in range(3):
        blank.write(np.full((240, 320, 3), 200, np.uint8))
    blank.release()
    proc = cli_here("track", tmp_path / "blank.avi", "--config", tmp_path / "ok.yaml", "--out",
               tmp_path / "b")
    assert_one_line_error(proc, "no arena circle")
    assert (tmp_path / "b.arena-detection.png").is_file() and not (tmp_path / "b").exists()


def test_self_touching_worm(cli, tmp_path):
    """A worm slides along a track into a ring slightly longer than itself and keeps turning:
    from frame 16 of 40 its mask is a closed ring with no pattern along the body, so the
    hidden ends come from the speed along the body measured before (and the midline's own
    feedback). The head stays first; the error it prints (``pytest -s``) is in the README."""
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
    contact = np.diff(errors[16:])
    print(f"self-touching worm: mean midline error at most {max(errors):.3f} width, growing by "
          f"{np.mean(contact):.3f} width a frame of contact ({len(errors) - 16} frames)")
    assert len(errors) >= 38 and max(errors) <= 0.35, np.round(errors, 2)


@pytest.mark.parametrize("n_frames", [40, 60])
def test_self_touching_filament(cli, tmp_path, n_frames):
    """The chain curls until its head touches its tail and stays touching for the last 40 % of
    the video: the mask is then a closed ring that hides both ends. The midline follows the
    body head first through every frame: the previous midline slid along itself by the
    measured slide of the pattern of bots and gaps, snapped sideways onto the skeleton.
    Asserted: the worst frame's mean error ≤ 0.20 width; ``pytest -s`` prints it."""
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
    print(f"self-touching filament, {n_frames} frames: mean midline error at most "
          f"{max(errors):.3f} width")
    assert max(errors) <= 0.20, np.round(errors, 2)


if __name__ == "__main__":  # PYTHONPATH=tests .venv/bin/python tests/tracker_node/test_track.py
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENES:
            work = Path(tmp)
            result = measure(name, *_track(name, work), work / f"{name}.avi")
            print(name, {k: round(v, 4) for k, v in result.items()})


@pytest.mark.parametrize("change,words", [
    ({"bead_diameter_m": 1e-6}, "not the configured bead_diameter_m 0.001 mm"),
    ({"contour_length_m": 0.001}, "not the configured contour_length_m 0.001 m"),
    ({}, None),
])
def test_a_filament_far_from_its_configured_size_is_warned_about(cli, tmp_path, change, words):
    """45 mm bots configured as 1 µm beads (t* 1 s for 10 s, W and ℓ_p/ℓ_c off, silently), a
    chain of 0.35 m configured as 1 mm long: one warning each; the true sizes, none. The
    rendered width and length are the renderer's, not the tracker's."""
    truth = render(tmp_path / "v.avi", n_frames=6)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({**truth.config, **change}))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
               tmp_path / "b", "--quiet")
    assert proc.returncode == 0, proc.stderr
    notes = [line for line in proc.stderr.splitlines() if "check the configuration's units" in line]
    if words is None:
        assert notes == [], proc.stderr
    else:
        assert len(notes) == 1 and words in notes[0], proc.stderr
        assert notes[0].startswith("filament-lab track: warning: ")
