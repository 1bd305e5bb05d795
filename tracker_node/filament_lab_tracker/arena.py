"""Finding the arena: its circle gives the centre and the metres-per-pixel scale.

A Hough transform (OpenCV) finds the circle; the radius is then refined on the azimuthally
averaged brightness profile, at the steepest bright-to-dark step outwards (the inner edge of a
dark wall), so that the configured ``arena_diameter_m`` maps onto the arena's inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from filament_lab_bags.errors import FilamentLabError


class ArenaNotFound(FilamentLabError):
    """No arena circle in the image."""


@dataclass(frozen=True)
class Calibration:
    """Pixel ↔ arena-frame mapping.

    Attributes:
        centre_px: Arena centre (column, row) in pixels.
        radius_px: Inner radius in pixels.
        metres_per_px: Scale (m/px).
    """

    centre_px: tuple[float, float]
    radius_px: float
    metres_per_px: float

    def to_metres(self, points_px: np.ndarray) -> np.ndarray:
        """Image points (column, row), shape (n, 2) → arena frame (x right, y up), metres."""
        pts = np.asarray(points_px, dtype=np.float64).reshape(-1, 2)
        x = (pts[:, 0] - self.centre_px[0]) * self.metres_per_px
        y = -(pts[:, 1] - self.centre_px[1]) * self.metres_per_px
        return np.column_stack([x, y])

    def inside_mask(self, shape: tuple[int, int], margin: float) -> np.ndarray:
        """uint8 mask of the arena's inside, ``margin`` × radius short of the wall."""
        mask = np.zeros(shape, dtype=np.uint8)
        centre = (int(round(self.centre_px[0])), int(round(self.centre_px[1])))
        cv2.circle(mask, centre, int(self.radius_px * (1 - margin)), 255, -1)
        return mask


def find_arena(frame_bgr: np.ndarray, arena_diameter_m: float) -> Calibration:
    """Locate the arena in one frame.

    Raises:
        ArenaNotFound: No circle of at least a third of the frame's size was found.
    """
    gray = cv2.cvtColor(frame_bgr, cv2.COLOR_BGR2GRAY)
    small = min(gray.shape)
    blur = cv2.medianBlur(gray, 5)
    circles = cv2.HoughCircles(blur, cv2.HOUGH_GRADIENT_ALT, dp=1.5, minDist=small,
                               param1=150, param2=0.6, minRadius=int(small * 0.25),
                               maxRadius=int(small * 0.55))
    if circles is None or not len(circles[0]):
        raise ArenaNotFound("no arena circle found in the first frame")
    cx, cy, r = (float(v) for v in max(circles[0], key=lambda c: c[2]))
    for _ in range(2):
        cx, cy, r = _refine(gray, cx, cy, r)
    return Calibration((cx, cy), r, arena_diameter_m / (2 * r))


def _refine(gray: np.ndarray, cx: float, cy: float, r: float) -> tuple[float, float, float]:
    """Inner wall edge along 360 rays (steepest bright-to-dark step, after a median over a
    few rays), then a least-squares circle through those points."""
    radii = np.arange(0.85 * r, 1.12 * r, 0.25)
    angles = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    xs = (cx + radii[:, None] * np.cos(angles)).astype(np.float32)
    ys = (cy + radii[:, None] * np.sin(angles)).astype(np.float32)
    samples = cv2.remap(cv2.GaussianBlur(gray, (5, 5), 0).astype(np.float32), xs, ys,
                        cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    steps = np.diff(samples, axis=0)
    edge = radii[np.argmin(steps, axis=0)] + 0.125
    keep = np.abs(edge - np.median(edge)) < 0.03 * r  # rays blocked by a tracer or the filament
    px = cx + edge[keep] * np.cos(angles[keep])
    py = cy + edge[keep] * np.sin(angles[keep])
    # x² + y² = 2 a x + 2 b y + c, linear in (a, b, c).
    design = np.column_stack([2 * px, 2 * py, np.ones(len(px))])
    (a, b, c), *_ = np.linalg.lstsq(design, px**2 + py**2, rcond=None)
    return float(a), float(b), float(np.sqrt(c + a * a + b * b))
