"""The tracker on footage it was not tuned to: ``tests/render_camera.py``, one condition at a time.

Each condition changes one thing a camera or an arena varies, from a base scene of 160 tracers in
compact clusters of up to 8 (squares touching at faces and at corners, at random rotations)
and a chain of 10 bots that pushes them. The configuration is the one a lab would write with
the default keys: ``tracer_shape`` is left at ``disc`` whatever the tracers are, and sizes are
the nominal ones. The truth is the renderer's, in metres. The thresholds are in
``CONDITIONS``; ``PYTHONPATH=tests .venv/bin/python tests/tracker_node/test_cameras.py``
prints the measured figures as the README's camera table:

- recall: tracers less than half hidden found within d/2, worst frame;
- error: mean distance of those from their truth, over d;
- clear: frames in which every cluster clear of the filament (one d or more from it) has
  exactly its size, with the pinned link rule (1.2 d, scipy on the true centres);
- exact: frames in which every cluster has its size, those the filament is pushing included.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import yaml
from camera_conditions import BASE, CONDITIONS, N_FRAMES, measure
from filament_lab_bags.reader import BagFrames
from render_camera import render, variant


@pytest.fixture(scope="module")
def footage(tmp_path_factory):
    """Each condition rendered and tracked once, on demand."""
    from support import run_cli

    done: dict[str, tuple] = {}

    def get(name):
        if name not in done:
            work = tmp_path_factory.mktemp("camera")
            truth = render(work / "v.avi", CONDITIONS[name][0], n_frames=N_FRAMES)
            (work / "c.yaml").write_text(yaml.safe_dump(truth.config))
            proc = run_cli("track", work / "v.avi", "--config", work / "c.yaml", "--out",
                           work / "bag", "--quiet")
            assert proc.returncode == 0, proc.stderr
            bag = BagFrames(work / "bag")
            frames = list(bag)
            done[name] = truth, frames, proc.stderr, bag.arena
        return done[name]

    return get


@pytest.mark.parametrize("name", list(CONDITIONS))
def test_condition(footage, name):
    _, least_recall, most_error, least_clear, least_exact = CONDITIONS[name]
    truth, frames, _, _ = footage(name)
    assert len(frames) >= N_FRAMES - 1
    got = measure(truth, frames)
    assert got["recall"] >= least_recall, got
    assert got["error_d"] <= most_error, got
    assert got["clear"] >= least_clear, got
    assert got["exact"] >= least_exact, got


def test_a_wrong_shape_or_size_is_named_once(footage):
    """The defaults say disc: square tracers are named, and tracers 20 % larger than
    configured are measured at 1.2² of the configured area; discs of the right size are not."""
    assert "tracer_shape is disc" in footage("squares aligned")[2]
    larger = footage("tracers 20 % larger")[2]
    assert larger.count("warning") == 1
    ratio = float(re.search(r"([\d.]+)× the", larger)[1])
    assert ratio == pytest.approx(1.2**2 * 4 / np.pi, abs=0.04)
    assert "warning" not in footage("discs")[2]


def test_n_tracers_rounds_each_frame_to_the_known_total(tmp_path):
    """Discs of ±15 % in size, one by one: counted by coverage alone the frames read more
    than 160 (printed); with `n_tracers: 160` every frame's counts are rounded to 160 and the
    clusters come out right in more frames. `track` ends with the tracers per frame against
    it, and /arena carries the configured number. A wrong `n_tracers: 40` is not rounded to
    (an outside read: 10 configured for 40 made the counts worse), and is warned about."""
    from support import run_cli

    scene = variant(BASE, tracer_shape="disc", polydispersity=0.15)
    truth = render(tmp_path / "v.avi", scene, n_frames=12)
    got = {}
    for known in (0, scene.n_tracers, 40):
        config = {**truth.config, **({"n_tracers": known} if known else {})}
        (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
        proc = run_cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
                       tmp_path / f"bag{known}")
        assert proc.returncode == 0, proc.stderr
        got[known] = measure(truth, list(BagFrames(tmp_path / f"bag{known}"))), proc.stdout
        noted = "filament-lab track: warning: in 12 frame(s) the blobs hold " in proc.stderr
        assert noted is (known == 40), proc.stderr
    assert got[40][0] == got[0][0]
    alone, constrained = got[0][0], got[scene.n_tracers][0]
    print(f"±15 % sizes counted by coverage alone: {160 + alone['count_min']}–"
          f"{160 + alone['count_max']} of 160 tracers a frame")
    assert alone["count_min"] > 0
    assert constrained["count_min"] == constrained["count_max"] == 0
    assert constrained["exact"] > alone["exact"]
    assert "tracers per frame 160, 160, 160 (min, median, max) against n_tracers 160 " \
        "(error +0 … +0)" in got[scene.n_tracers][1]
    assert f"tracers per frame {160 + alone['count_min']}" in got[0][1]
    frames = BagFrames(tmp_path / "bag160")
    next(iter(frames))
    assert frames.arena is not None and frames.arena.n_tracers == 160


def _track_with_tracer_bounds(tmp_path, bounds):
    from support import run_cli

    truth = render(tmp_path / "v.avi", BASE, n_frames=3)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({**truth.config, "tracer_hsv": bounds}))
    proc = run_cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
                   tmp_path / "bag")
    assert proc.returncode == 0, proc.stderr
    return proc


def test_no_tracer_found_is_said(tmp_path):
    """Tracer bounds that match nothing: the frames are still tracked (a filament alone is an
    experiment), and one warning says no tracer was found."""
    proc = _track_with_tracer_bounds(tmp_path, [[90, 250, 250], [91, 255, 255]])
    assert proc.stderr.count("no tracer was found in any frame") == 1
    assert "tracers per frame 0, 0, 0" in proc.stdout


def test_a_tracer_colour_that_catches_the_floor_is_skipped_and_named(tmp_path):
    """Bounds wide enough to take the floor make one blob of thousands of tracers' area: it is
    skipped (not split by k-means for minutes) and named in one warning."""
    proc = _track_with_tracer_bounds(tmp_path, [[0, 0, 0], [179, 255, 255]])
    assert proc.stderr.count("skipped as not tracers") == 1, proc.stderr


def _table() -> None:
    """Render and track every condition; print the README's table (Markdown)."""
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    cli = Path(sys.executable).with_name("filament-lab")
    print("| condition | recall | error / d | clusters clear of the filament exact | "
          "all clusters exact | tracers per frame − truth |")
    print("|---|---|---|---|---|---|")
    for name, (scene, *_) in CONDITIONS.items():
        work = Path(tempfile.mkdtemp())
        truth = render(work / "v.avi", scene, n_frames=N_FRAMES)
        (work / "c.yaml").write_text(yaml.safe_dump(truth.config))
        subprocess.run([str(cli), "track", str(work / "v.avi"), "--config", str(work / "c.yaml"),
                        "--out", str(work / "bag"), "--quiet"], check=True,
                       capture_output=True)
        got = measure(truth, list(BagFrames(work / "bag")))
        print(f"| {name} | {got['recall']:.1%} | {got['error_d']:.3f} | {got['clear']:.0%} | "
              f"{got['exact']:.0%} | {got['count_min']:+d} … {got['count_max']:+d} |",
              flush=True)


if __name__ == "__main__":  # PYTHONPATH=tests .venv/bin/python tests/tracker_node/test_cameras.py
    _table()


@pytest.mark.parametrize("name", ["worm dish (35 mm, 0.7 mm grains)", "discs"])
def test_the_arena_centre_and_scale_at_real_scale(footage, name):
    """The worm dish at 35 mm (and the robot arena): /arena's centre within 0.1 px of where
    the camera sees the arena's centre, and its scale within 0.1 % of the camera's pixels per
    metre on the floor (f / height); ``pytest -s`` prints both."""
    from render_camera import project

    truth, _, _, arena = footage(name)
    scene = truth.scene
    camera = arena.extra["camera"]
    centre = project(scene, np.zeros((1, 2)))[0]
    offset = np.hypot(*(np.array(camera["centre_px"]) - centre))
    metres_per_px = scene.arena_diameter_m / (scene.fill * scene.size_px)
    print(f"{name}: /arena's centre {offset:.4f} px from the camera's, scale off by "
          f"{abs(camera['metres_per_px'] / metres_per_px - 1) * 100:.4f} %")
    assert offset < 0.1, (camera, centre)
    assert camera["metres_per_px"] == pytest.approx(metres_per_px, rel=1e-3)
