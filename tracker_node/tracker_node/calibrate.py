"""Camera calibration from checkerboard views (OpenCV), and undistortion of tracked frames.

``filament-lab calibrate`` finds the inner corners of a checkerboard in images (or in frames of
a video), solves for the camera matrix and distortion coefficients, and writes them as YAML:
``camera_matrix`` (3×3), ``dist_coeffs``, ``image_width``, ``image_height``, ``rms_px``. A
tracking configuration that names this file under ``calibration`` has every frame undistorted
before tracking.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
from bags.errors import FilamentLabError

VIDEO_SUFFIXES = {".avi", ".mp4", ".mov", ".mkv", ".mjpg", ".webm"}


class CalibrationError(FilamentLabError):
    """Too few usable checkerboard views, or an unreadable calibration file."""


def _views(paths: list[Path], every: int) -> list[np.ndarray]:
    images = []
    for path in paths:
        if not path.is_file():
            raise CalibrationError(f"{path}: no such file")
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
    return images


def calibrate(paths: list[Path], *, pattern: tuple[int, int], square_m: float,
              every: int = 10) -> dict:
    """Solve for the camera from checkerboard views.

    Args:
        paths: Images and/or videos of the board.
        pattern: Inner corners (columns, rows).
        square_m: Side of one square (m).
        every: Use every this many frames of a video.
    """
    board = np.zeros((pattern[0] * pattern[1], 3), np.float32)
    board[:, :2] = np.mgrid[0 : pattern[0], 0 : pattern[1]].T.reshape(-1, 2) * square_m
    object_points: list[np.ndarray] = []
    image_points: list[np.ndarray] = []
    size: tuple[int, int] = (0, 0)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    for image in _views(paths, every):
        gray = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        size = gray.shape[::-1]
        found, corners = cv2.findChessboardCorners(gray, pattern)
        if not found:
            continue
        corners = cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), criteria)
        object_points.append(board)
        image_points.append(corners)
    if len(image_points) < 4:
        raise CalibrationError(f"the board was found in {len(image_points)} views; need at "
                               "least 4 (check --pattern: inner corners, columns x rows)")
    rms, matrix, dist, _, _ = cv2.calibrateCamera(object_points, image_points, size, None, None)
    return {"camera_matrix": matrix.tolist(), "dist_coeffs": dist.ravel().tolist(),
            "image_width": int(size[0]), "image_height": int(size[1]), "rms_px": float(rms),
            "views": len(image_points)}


def load_calibration(path: Path) -> dict:
    """Read a calibration YAML written by :func:`calibrate`."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
        matrix = np.array(data["camera_matrix"], dtype=np.float64).reshape(3, 3)
        dist = np.array(data["dist_coeffs"], dtype=np.float64).ravel()
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as err:
        raise CalibrationError(
            f"{path}: not a calibration file ({err.__class__.__name__})") from None
    return {**data, "camera_matrix": matrix, "dist_coeffs": dist}


class Undistorter:
    """Precomputed undistortion maps for frames of one size (a remap per frame)."""

    def __init__(self, calibration: dict, shape: tuple[int, int]) -> None:
        h, w = shape
        self.maps = cv2.initUndistortRectifyMap(calibration["camera_matrix"],
                                                calibration["dist_coeffs"], None,
                                                calibration["camera_matrix"], (w, h),
                                                cv2.CV_16SC2)

    def __call__(self, frame: np.ndarray) -> np.ndarray:
        return cv2.remap(frame, self.maps[0], self.maps[1], cv2.INTER_LINEAR)
