"""`track --suggest-hsv`, `--preview` and `--annotate`, on the second renderer's footage."""

import cv2
import numpy as np
import pytest
import yaml
from camera_conditions import CONDITIONS, measure
from filament_lab_bags.reader import BagFrames
from filament_lab_tracker.config import TrackConfig
from render_camera import board_views, project, render
from support import assert_one_line_error


@pytest.mark.parametrize("name", ["discs", "squares at random rotations",
                                  "worm dish (35 mm, 0.7 mm grains)"])
def test_suggested_bounds_track_as_well_as_a_labs(cli, tmp_path, name):
    """Bounds proposed from the first frame, with only arena_diameter_m known, are valid
    configuration and track every tracer: recall ≥ 98 %, clusters exact in ≥ 95 % of frames,
    error ≤ 0.05 d (measured 0.010 d on discs, 0.044 d on the worm dish's grains)."""
    scene = CONDITIONS[name][0]
    truth = render(tmp_path / "v.avi", scene, n_frames=6)
    (tmp_path / "a.yaml").write_text(yaml.safe_dump({"arena_diameter_m":
                                                     scene.arena_diameter_m}))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "a.yaml", "--suggest-hsv")
    assert proc.returncode == 0, proc.stderr
    suggested = yaml.safe_load(proc.stdout)
    assert set(suggested) == {"chain_hsv", "tracer_hsv"}
    config = {k: v for k, v in truth.config.items() if not k.endswith("_hsv")} | suggested
    TrackConfig.from_dict(config)  # valid as it stands
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
               tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    got = measure(truth, list(BagFrames(tmp_path / "bag")))
    assert got["recall"] >= 0.98 and got["exact"] >= 0.95 and got["error_d"] <= 0.05, got


def test_preview_draws_what_the_tracker_sees(cli, tmp_path):
    """One frame: the arena circle at the found radius, the tracer mask tinted green under
    every tracer, the filament's magenta, and the head's red dot at the true head."""
    from filament_lab_tracker.arena import find_arena
    from filament_lab_tracker.preview import ARENA_BGR, HEAD_BGR

    scene = CONDITIONS["discs"][0]
    truth = render(tmp_path / "v.avi", scene, n_frames=12)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--preview",
               tmp_path / "p.png", "--frame", "10")
    assert proc.returncode == 0, proc.stderr
    assert "frame 10: 160 tracers, a midline" in proc.stdout
    image = cv2.imread(str(tmp_path / "p.png"))
    assert image.shape == (scene.size_px, scene.size_px, 3)
    first = cv2.VideoCapture(str(tmp_path / "v.avi")).read()[1]
    arena = find_arena(first, scene.arena_diameter_m)
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.column_stack([arena.centre_px[0] + arena.radius_px * np.cos(angles),
                            arena.centre_px[1] + arena.radius_px * np.sin(angles)])
    on_ring = [np.abs(image[int(round(y)), int(round(x))].astype(int) - ARENA_BGR).max() < 60
               for x, y in ring]
    assert np.mean(on_ring) > 0.9
    centres = np.round(project(scene, truth.tracers_m[10])).astype(int)
    pixels = image[centres[:, 1], centres[:, 0]].astype(int)
    assert np.mean(pixels[:, 1] > pixels[:, 0] + 40) > 0.95  # green over a dark tracer
    hx, hy = np.round(project(scene, truth.beads_m[10][:1])[0]).astype(int)
    assert np.abs(image[hy, hx].astype(int) - HEAD_BGR).max() < 60
    again = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--preview",
                tmp_path / "p.png")
    assert again.returncode == 2 and "--force" in again.stderr


def test_annotate_writes_every_frame(cli, tmp_path):
    scene = CONDITIONS["discs"][0]
    truth = render(tmp_path / "v.avi", scene, n_frames=8)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
               tmp_path / "bag", "--annotate", tmp_path / "a.mp4", "--quiet")
    assert proc.returncode == 0, proc.stderr
    video = cv2.VideoCapture(str(tmp_path / "a.mp4"))
    frames = []
    ok, frame = video.read()
    while ok:
        frames.append(frame)
        ok, frame = video.read()
    assert len(frames) == 8 and frames[0].shape == (scene.size_px, scene.size_px, 3)
    plain = cv2.VideoCapture(str(tmp_path / "v.avi")).read()[1]
    assert np.abs(frames[0].astype(int) - plain.astype(int)).mean() > 1.0  # an overlay


def test_bad_use_is_one_line(cli_here, tmp_path):
    scene = CONDITIONS["discs"][0]
    truth = render(tmp_path / "v.avi", scene, n_frames=2)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    (tmp_path / "none.yaml").write_text("system: robot\n")
    assert_one_line_error(cli_here("track", tmp_path / "v.avi", "--config", tmp_path / "none.yaml",
                              "--suggest-hsv"), "needs arena_diameter_m")
    assert_one_line_error(cli_here("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml"),
                          "needs --out")
    assert_one_line_error(cli_here("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml",
                              "--preview", tmp_path / "p.png", "--frame", "99"), "no frame 99")
    blank = cv2.VideoWriter(str(tmp_path / "blank.avi"), cv2.VideoWriter.fourcc(*"MJPG"), 20,
                            (320, 240))
    for _ in range(2):
        frame = np.full((240, 320, 3), 200, np.uint8)
        cv2.circle(frame, (160, 120), 100, (60, 60, 60), 8)
        blank.write(frame)
    blank.release()
    (tmp_path / "a.yaml").write_text("arena_diameter_m: 1.0\n")
    assert_one_line_error(cli_here("track", tmp_path / "blank.avi", "--config", tmp_path / "a.yaml",
                              "--suggest-hsv"), "blank.avi")
    # Outputs a user can get wrong (an outside check found each as a traceback or worse).
    size = (tmp_path / "v.avi").stat().st_size
    for args, words in (
            (("--preview", tmp_path / "p.txt"), "write a .png"),
            (("--preview", tmp_path), "write a .png"),
            (("--out", tmp_path / "bag", "--annotate", tmp_path / "v.avi", "--force"),
             "is the video being tracked"),
            (("--out", tmp_path / "bag2", "--annotate", tmp_path / "a.txt"), "write a .mp4"),
            (("--out", tmp_path / "bag3", "--frame", "3"), "--frame goes with --preview"),
            (("--out", "/proc/filament-lab-bag"), "/proc/filament-lab-bag")):
        proc = cli_here("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", *args)
        assert_one_line_error(proc, words)
        assert "WARN" not in proc.stderr
    assert (tmp_path / "v.avi").stat().st_size == size
    views = board_views(scene, tmp_path, n=5)
    assert_one_line_error(cli_here("calibrate", *views, "--pattern", "9x6", "--square-m", 0.05,
                              "--out", "/proc/filament-lab-camera.yaml"),
                          "/proc/filament-lab-camera.yaml")
    # Tracers too close to the floor's colour to form a cluster of their own: said, not guessed.
    render(tmp_path / "pale.avi", CONDITIONS["tracers close to the floor's colour"][0],
           n_frames=1)
    (tmp_path / "b.yaml").write_text("arena_diameter_m: 1.2\n")
    assert_one_line_error(cli_here("track", tmp_path / "pale.avi", "--config", tmp_path / "b.yaml",
                              "--suggest-hsv"), "do not separate into a filament and tracers")
