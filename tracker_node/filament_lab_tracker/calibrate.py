"""Camera calibration from checkerboard views (OpenCV), and undistortion of tracked frames.

``filament-lab calibrate`` finds the inner corners of a checkerboard in images (or in frames of
a video), solves for the camera matrix and distortion coefficients, and writes them as YAML:
``camera_matrix`` (3×3), ``dist_coeffs``, ``image_width``, ``image_height``, ``rms_px``. A
tracking configuration that names this file under ``calibration`` has every frame undistorted
before tracking.

A camera a few degrees off vertical sees the round arena as an ellipse, and its scale changes
across the floor (by about tilt × arena radius / camera height: 1.7 % over a 1.2 m arena at 3°
from 1.8 m), which moves tracers near the wall by a third of a 2 cm tracer. ``--floor IMAGE``,
one image of the same board lying flat on the arena floor, adds ``floor_homography``: the map
from the floor (m, the board's frame) to the undistorted image. Frames are then rectified into
a top view, a similarity of the floor, before tracking.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from filament_lab_bags.errors import FilamentLabError, not_a_file

VIDEO_SUFFIXES = {".avi", ".mp4", ".mov", ".mkv", ".mjpg", ".webm"}


class CalibrationError(FilamentLabError):
    """Too few usable checkerboard views, or an unreadable calibration file."""


def _views(paths: list[Path], every: int) -> list[np.ndarray]:
    images = []
    for path in paths:
        if not path.is_file():
            raise CalibrationError(not_a_file(path, "file"))
        if path.suffix.lower() in VIDEO_SUFFIXES:
            capture = cv2.VideoCapture(str(path))
            index, (ok, frame) = 0, capture.read()
            while ok:
                if index % every == 0:
                    images.append(frame)
                index += 1
                ok, frame = capture.read()
        else:
            image = cv2.imread(str(path))
            if image is None:
                raise CalibrationError(f"{path}: not an image")
            images.append(image)
        if images and images[-1].shape != images[0].shape:  # one camera, one resolution
            h, w = images[0].shape[:2]
            raise CalibrationError(f"{path}: its frames are {images[-1].shape[1]}×"
                                   f"{images[-1].shape[0]} px where the first view's are {w}×{h}:"
                                   " calibrate one camera at one resolution")
    return images


def _corners(gray: np.ndarray, pattern: tuple[int, int]) -> np.ndarray | None:
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    found, corners = cv2.findChessboardCorners(gray, pattern)
    if not found:
        return None
    return cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), criteria)


def calibrate(paths: list[Path], *, pattern: tuple[int, int], square_m: float,
              every: int = 10, floor: Path | None = None) -> dict:
    """Solve for the camera from checkerboard views.

    Args:
        paths: Images and/or videos of the board.
        pattern: Inner corners (columns, rows).
        square_m: Side of one square (m).
        every: Use every this many frames of a video.
        floor: An image of the board lying on the arena floor, for ``floor_homography``.
    """
    board = np.zeros((pattern[0] * pattern[1], 3), np.float32)
    board[:, :2] = np.mgrid[0 : pattern[0], 0 : pattern[1]].T.reshape(-1, 2) * square_m
    object_points: list[np.ndarray] = []
    image_points: list[np.ndarray] = []
    size: tuple[int, int] = (0, 0)
    for image in _views(paths, every):
        gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        size = gray.shape[::-1]
        corners = _corners(gray, pattern)
        if corners is None:
            continue
        object_points.append(board)
        image_points.append(corners)
    if len(image_points) < 4:
        raise CalibrationError(f"the board was found in {len(image_points)} views; need at "
                               "least 4 (check --pattern: inner corners, columns x rows)")
    if len({c.tobytes() for c in image_points}) < 4:  # one image given four times
        raise CalibrationError("the board was found in fewer than 4 different views (the same "
                               "image given again adds nothing); need at least 4")
    rms, matrix, dist, _, _ = cv2.calibrateCamera(object_points, image_points, size, None, None)
    result = {"camera_matrix": matrix.tolist(), "dist_coeffs": dist.ravel().tolist(),
              "image_width": int(size[0]), "image_height": int(size[1]), "rms_px": float(rms),
              "views": len(image_points)}
    if floor is not None:
        result.update(_floor(floor, board[:, :2], pattern, matrix, dist, size))
    return result


def _floor(path: Path, board_m: np.ndarray, pattern: tuple[int, int], matrix: np.ndarray,
           dist: np.ndarray, size: tuple[int, int]) -> dict:
    """The homography floor (m) → undistorted image (px) from the board lying on the floor."""
    images = _views([path], 1)
    if len(images) != 1:
        raise CalibrationError(f"{path}: --floor takes one image of the board on the floor")
    if images[0].shape[1::-1] != tuple(size):
        raise CalibrationError(f"{path}: the floor image is {images[0].shape[1]}×"
                               f"{images[0].shape[0]} px and the views {size[0]}×{size[1]}: "
                               "take it with the same camera at the same resolution")
    corners = _corners(cv2.cvtColor(images[0], cv2.COLOR_BGR2GRAY), pattern)
    if corners is None:
        raise CalibrationError(f"{path}: the board was not found on the floor image")
    flat = cv2.undistortPoints(corners, matrix, dist, P=matrix).reshape(-1, 2)
    homography, _ = cv2.findHomography(board_m.astype(np.float64), flat, 0)
    if homography is None:
        raise CalibrationError(f"{path}: no floor homography from the board's corners")
    seen = cv2.perspectiveTransform(board_m.reshape(-1, 1, 2).astype(np.float64), homography)
    rms = float(np.sqrt(np.mean(np.sum((seen.reshape(-1, 2) - flat) ** 2, axis=1))))
    return {"floor_homography": homography.tolist(), "floor_rms_px": rms}


#: The keys :func:`calibrate` writes; a file with others is not one of its files.
CALIBRATION_KEYS = ("camera_matrix", "dist_coeffs", "image_width", "image_height", "rms_px",
                    "views", "floor_homography", "floor_rms_px")


def load_calibration(path: Path) -> dict:
    """Read a calibration YAML written by :func:`calibrate`.

    Raises:
        CalibrationError: Not a mapping, a key missing or unknown, or a value that is not what
            OpenCV takes (named in one line).
    """
    import difflib

    from filament_lab_bags.values import is_real, is_whole
    from filament_lab_bags.yamlfile import load_yaml

    data = load_yaml(Path(path), error=CalibrationError, what="calibration file")
    if not isinstance(data, dict):
        raise CalibrationError(f"{path}: a calibration file is a mapping of "
                               f"{', '.join(CALIBRATION_KEYS[:5])}, …")
    for key in data:
        if key not in CALIBRATION_KEYS:
            near = difflib.get_close_matches(str(key), CALIBRATION_KEYS, n=1)
            raise CalibrationError(f"{path}: unknown key {key!r}"
                                   + (f"; did you mean {near[0]!r}?" if near else "")
                                   + f" (a calibration file has {', '.join(CALIBRATION_KEYS)})")
    missing = [key for key in ("camera_matrix", "dist_coeffs") if key not in data]
    if missing:
        raise CalibrationError(f"{path}: not a calibration file: no {' and no '.join(missing)}")
    matrix = _numbers(data["camera_matrix"], 9)
    if matrix is None or not (matrix[0] > 0 and matrix[4] > 0
                              and np.allclose(matrix[6:], [0, 0, 1])):
        raise CalibrationError(f"{path}: camera_matrix is not a camera's [[fx, 0, cx], "
                               "[0, fy, cy], [0, 0, 1]] with fx, fy > 0 px")
    dist = _numbers(data["dist_coeffs"], None)
    if dist is None or len(dist) not in (4, 5, 8, 12, 14):
        raise CalibrationError(f"{path}: dist_coeffs must be 4, 5, 8, 12 or 14 finite numbers "
                               "(OpenCV's k1 k2 p1 p2 [k3 …])")
    for key in ("image_width", "image_height", "views"):
        if key in data and not (is_whole(data[key]) and 0 < data[key] <= 100_000):
            raise CalibrationError(f"{path}: {key} must be a whole number from 1 to 100000, "
                                   f"got {data[key]!r}")
    for key in ("rms_px", "floor_rms_px"):
        if key in data and not (is_real(data[key]) and data[key] >= 0):
            raise CalibrationError(f"{path}: {key} must be a number of pixels ≥ 0, got "
                                   f"{data[key]!r}")
    out = {**data, "camera_matrix": matrix.reshape(3, 3), "dist_coeffs": dist}
    if "floor_homography" in data:
        floor = _numbers(data["floor_homography"], 9)
        if floor is None or np.linalg.cond(floor.reshape(3, 3)) > 1e12:
            raise CalibrationError(f"{path}: floor_homography is not an invertible 3×3 matrix "
                                   "of finite numbers")
        out["floor_homography"] = floor.reshape(3, 3)
    return out


def _numbers(value: object, size: int | None) -> np.ndarray | None:
    """``value`` as a flat float64 array of finite numbers (a list, or a list of equal rows, of
    ``size`` numbers when given), or None."""
    from filament_lab_bags.values import is_real

    rows = value if isinstance(value, list) else None
    if rows and all(isinstance(row, list) for row in rows):
        if len({len(row) for row in rows}) != 1:
            return None
        rows = [x for row in rows for x in row]
    if not rows or not all(is_real(x) for x in rows) or (size is not None
                                                           and len(rows) != size):
        return None
    return np.array(rows, dtype=np.float64)


def top_view(homography: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """The map from top-view pixels to undistorted image pixels (3×3): a similarity of the floor
    (equal scale on both axes, no shear) that matches the image at its centre in scale and
    orientation, followed by ``homography``.

    Top-view pixel q goes to floor point X = X_c + Q (q − c) / s, where c is the image centre,
    X_c the floor point it sees, s the local pixels per metre and Q the rotation (or
    reflection) nearest to the local inverse Jacobian (polar decomposition)."""
    h, w = shape
    c = np.array([(w - 1) / 2, (h - 1) / 2])
    inverse = np.linalg.inv(homography)

    def to_floor(p: np.ndarray) -> np.ndarray:
        v = inverse @ np.array([p[0], p[1], 1.0])
        return v[:2] / v[2]

    x_c = to_floor(c)
    step = 1.0
    jac_inv = np.column_stack([(to_floor(c + [step, 0]) - to_floor(c - [step, 0])) / (2 * step),
                               (to_floor(c + [0, step]) - to_floor(c - [0, step])) / (2 * step)])
    u, sigma, vt = np.linalg.svd(jac_inv)
    rotation = u @ vt
    metres_per_px = float(np.sqrt(abs(np.linalg.det(jac_inv))))
    similarity = np.eye(3)
    similarity[:2, :2] = rotation * metres_per_px
    similarity[:2, 2] = x_c - similarity[:2, :2] @ c
    return homography @ similarity


class Undistorter:
    """Precomputed undistortion maps for frames of one size (a remap per frame); with a
    ``floor_homography``, frames are also rectified into a top view (:func:`top_view`)."""

    def __init__(self, calibration: dict, shape: tuple[int, int]) -> None:
        h, w = shape
        made = (calibration.get("image_width"), calibration.get("image_height"))
        if None not in made and made != (w, h):
            raise CalibrationError(f"the calibration was made on {made[0]}×{made[1]} px images "
                                   f"and the video is {w}×{h} px: calibrate this camera at "
                                   "this resolution")
        matrix = calibration["camera_matrix"]
        target = matrix
        if calibration.get("floor_homography") is not None:
            # OpenCV maps a target pixel through inv(target) to normalised coordinates.
            target = np.linalg.inv(np.linalg.inv(matrix) @ top_view(
                calibration["floor_homography"], shape))
        self.maps = cv2.initUndistortRectifyMap(matrix, calibration["dist_coeffs"], None,
                                                target, (w, h), cv2.CV_16SC2)

    def __call__(self, frame: np.ndarray) -> np.ndarray:
        return cv2.remap(frame, self.maps[0], self.maps[1], cv2.INTER_LINEAR)
