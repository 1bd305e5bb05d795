"""`filament-lab calibrate` recovers a known camera from rendered, distorted checkerboards, and
`--floor` the tilt of a camera that is not quite vertical (tests/render_camera.py)."""

import cv2
import numpy as np
import pytest
import yaml
from camera_conditions import BASE, measure
from filament_lab_bags.reader import BagFrames
from render_arena import render
from render_camera import board_views, floor_board, variant
from render_camera import render as render_camera

K = np.array([[700.0, 0, 322.0], [0, 700.0, 238.0], [0, 0, 1]])
DIST = np.array([-0.25, 0.08, 0.0, 0.0, 0.0])
SQUARE = 0.03
PATTERN = (9, 6)


def _board_view(rvec, tvec, size=(640, 480)):
    """What the camera sees: each pixel undistorted to a ray, intersected with the board."""
    w, h = size
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    rays = cv2.undistortPoints(np.stack([u.ravel(), v.ravel()], 1)[:, None], K, DIST)[:, 0]
    rot, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64))
    plane = np.linalg.inv(np.column_stack([rot[:, 0], rot[:, 1], np.ravel(tvec)]))
    board = plane @ np.vstack([rays.T, np.ones(len(rays))])
    bx, by = board[0] / board[2], board[1] / board[2]
    inside = (bx > -SQUARE) & (bx < PATTERN[0] * SQUARE) & (by > -SQUARE) & (
        by < PATTERN[1] * SQUARE)
    dark = ((np.floor(bx / SQUARE) + np.floor(by / SQUARE)) % 2 == 0) & inside
    image = np.where(inside, np.where(dark, 30, 225), 140).reshape(h, w).astype(np.uint8)
    return cv2.cvtColor(cv2.GaussianBlur(image, (3, 3), 0), cv2.COLOR_GRAY2BGR)


def test_recovers_the_camera(cli, tmp_path):
    rng = np.random.default_rng(4)
    centre = np.array([4 * SQUARE, 2.5 * SQUARE, 0.0])
    for k in range(10):
        rvec = rng.uniform(-0.35, 0.35, 3)
        rot, _ = cv2.Rodrigues(rvec)
        tvec = np.array([rng.uniform(-0.05, 0.05), rng.uniform(-0.04, 0.04),
                         rng.uniform(0.45, 0.6)]) - rot @ centre
        cv2.imwrite(str(tmp_path / f"view{k}.png"), _board_view(rvec, tvec))
    views = sorted(tmp_path.glob("view*.png"))
    proc = cli("calibrate", *views, "--pattern", "9x6", "--square-m", SQUARE, "--out",
               tmp_path / "camera.yaml")
    assert proc.returncode == 0, proc.stderr
    result = yaml.safe_load((tmp_path / "camera.yaml").read_text())
    matrix = np.array(result["camera_matrix"])
    assert result["views"] >= 8 and result["rms_px"] < 0.5
    assert matrix[0, 0] == pytest.approx(700.0, rel=0.02)
    assert matrix[1, 1] == pytest.approx(700.0, rel=0.02)
    assert matrix[0, 2] == pytest.approx(322.0, abs=5) and matrix[1, 2] == pytest.approx(238, abs=5)
    assert result["dist_coeffs"][0] == pytest.approx(-0.25, abs=0.05)
    again = cli("calibrate", *views, "--pattern", "9x6", "--square-m", SQUARE, "--out",
                tmp_path / "camera.yaml")
    assert again.returncode == 2 and "--force" in again.stderr
    bad = cli("calibrate", *views[:3], "--pattern", "7x7", "--square-m", SQUARE, "--out",
              tmp_path / "x.yaml")
    assert bad.returncode == 2 and "need at least 4" in bad.stderr


def _distort_video(src, dst, camera, dist):
    """What a lens with ``dist`` shows of the rendered scene: each output pixel samples the
    scene at its undistorted position (cv2.undistortPoints, point by point, not the tracker's
    initUndistortRectifyMap)."""
    cap = cv2.VideoCapture(str(src))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    h, w = frames[0].shape[:2]
    u, v = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    scene = cv2.undistortPoints(np.stack([u.ravel(), v.ravel()], 1)[:, None], camera, dist,
                                P=camera)[:, 0]
    map_x = scene[:, 0].reshape(h, w).astype(np.float32)
    map_y = scene[:, 1].reshape(h, w).astype(np.float32)
    writer = cv2.VideoWriter(str(dst), cv2.VideoWriter_fourcc(*"MJPG"), 20.0, (w, h))
    for frame in frames:
        writer.write(cv2.remap(frame, map_x, map_y, cv2.INTER_LINEAR))
    writer.release()


def _tracer_error_m(truth, frames):
    true_m = np.column_stack([(truth.tracers_px[:, 0] - truth.centre_px[0]),
                              -(truth.tracers_px[:, 1] - truth.centre_px[1])])
    true_m = true_m * truth.metres_per_px
    worst = []
    for frame in frames:
        dist = np.hypot(*(true_m[:, None] - frame.tracers[None]).transpose(2, 0, 1))
        worst.append(dist.min(axis=1).max())
    return float(np.max(worst))


def test_track_undistorts_with_a_calibration(cli, tmp_path):
    """A barrel-distorted video: tracked with its calibration, tracers land where the scene has
    them (worst error 1.9 mm measured, < 0.15 d = 3 mm asserted); tracked without it, 9.2 mm off
    near the edge (> 0.2 d asserted). An undistortion that returns the frame fails it."""
    truth = render(tmp_path / "scene.avi", n_frames=6)
    camera = np.array([[900.0, 0, 396.0], [0, 900.0, 405.0], [0, 0, 1]])
    dist = np.array([-0.22, 0.05, 0.0, 0.0, 0.0])
    _distort_video(tmp_path / "scene.avi", tmp_path / "v.avi", camera, dist)
    lens = {"camera_matrix": camera.tolist(), "dist_coeffs": dist.tolist(),
            "image_width": 800, "image_height": 800}
    (tmp_path / "camera.yaml").write_text(yaml.safe_dump(lens))
    plain = dict(truth.config)
    (tmp_path / "plain.yaml").write_text(yaml.safe_dump(plain))
    (tmp_path / "calibrated.yaml").write_text(yaml.safe_dump({**plain,
                                                              "calibration": "camera.yaml"}))
    error = {}
    for name in ("plain", "calibrated"):
        proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / f"{name}.yaml", "--out",
                   tmp_path / name, "--quiet")
        assert proc.returncode == 0, proc.stderr
        frames = list(BagFrames(tmp_path / name))
        assert len(frames) == 6
        error[name] = _tracer_error_m(truth, frames)
    d = truth.config["tracer_diameter_m"]
    assert error["calibrated"] < 0.15 * d, error
    assert error["plain"] > 0.2 * d, error
    (tmp_path / "missing.yaml").write_text(yaml.safe_dump({**plain, "calibration": "nope.yaml"}))
    proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "missing.yaml", "--out",
               tmp_path / "m", "--quiet")
    assert proc.returncode == 2 and "does not exist" in proc.stderr


@pytest.mark.parametrize(("tilt_deg", "dist"), [(3.0, (0, 0, 0, 0, 0)),
                                               (0.0, (-0.2, 0.05, 0, 0, 0)),
                                               (4.0, (-0.15, 0.03, 0, 0, 0))],
                         ids=["tilted 3°", "barrel lens", "tilted 4° and a barrel lens"])
def test_a_tilted_camera_and_a_distorting_lens_are_calibrated_away(tmp_path, tilt_deg, dist):
    """The camera off vertical (the arena an ellipse, its scale changing across the floor) or
    a lens that bends straight lines: ten views of a board held in front of the same camera
    and one of it lying on the floor go to `filament-lab calibrate --floor`; tracked with that
    calibration, tracers land within 0.03 d of the truth, and without it more than 0.15 d off
    (``pytest -s`` prints both errors)."""
    from support import run_cli

    scene = variant(BASE, tilt_deg=tilt_deg, dist=dist)
    truth = render_camera(tmp_path / "v.avi", scene, n_frames=6)
    views = board_views(scene, tmp_path, n=10)
    floor_board(scene, tmp_path / "floor.png")
    proc = run_cli("calibrate", *views, "--pattern", "9x6", "--square-m", 0.05, "--floor",
                   tmp_path / "floor.png", "--out", tmp_path / "camera.yaml")
    assert proc.returncode == 0, proc.stderr
    assert "floor homography" in proc.stdout
    got = {}
    for name, extra in (("plain", {}), ("calibrated", {"calibration": "camera.yaml"})):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump({**truth.config, **extra}))
        proc = run_cli("track", tmp_path / "v.avi", "--config", tmp_path / f"{name}.yaml",
                       "--out", tmp_path / name, "--quiet")
        assert proc.returncode == 0, proc.stderr
        got[name] = measure(truth, list(BagFrames(tmp_path / name)))
    print(f"tilt {tilt_deg:g}°, lens k = {dist[:2]}: tracer error {got['plain']['error_d']:.3f} d "
          f"uncalibrated, {got['calibrated']['error_d']:.3f} d calibrated")
    assert got["calibrated"]["error_d"] <= 0.03, got
    assert got["calibrated"]["recall"] >= 0.98 and got["calibrated"]["exact"] >= 0.95, got
    assert got["plain"]["error_d"] > 0.15, got


def test_a_floor_image_without_the_board_is_one_line(tmp_path, cli_here):
    from support import assert_one_line_error

    views = board_views(BASE, tmp_path, n=6)
    render_camera(tmp_path / "v.avi", BASE, n_frames=1)
    cv2.imwrite(str(tmp_path / "arena.png"), cv2.VideoCapture(str(tmp_path / "v.avi")).read()[1])
    proc = cli_here("calibrate", *views, "--pattern", "9x6", "--square-m", 0.05, "--floor",
               tmp_path / "arena.png", "--out", tmp_path / "camera.yaml")
    assert_one_line_error(proc, "the board was not found on the floor image")
    assert not (tmp_path / "camera.yaml").exists()
