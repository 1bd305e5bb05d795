"""The distance transform behind W: OpenCV's exact Euclidean transform (cv2.DIST_MASK_PRECISE,
what filament_lab_analysis.footprint uses) against scipy.ndimage.distance_transform_edt on
footprints the
size W windows make (the paper's arena at 16 px per filament width: 800 × 800 px), in the same
run. Prints the speed ratio and the largest difference of the peak (px) over the masks.
"""

from __future__ import annotations

import cv2
import numpy as np
from common import best_time
from scipy import ndimage


def footprints(n: int, size: int = 800, seed: int = 0) -> list[np.ndarray]:
    """Thick random walks (a filament's swept band, 16 px wide) filling part of the frame."""
    rng = np.random.default_rng(seed)
    masks = []
    for _ in range(n):
        mask = np.zeros((size, size), np.uint8)
        xy = np.array([size / 2, size / 2])
        heading = rng.uniform(0, 2 * np.pi)
        points = []
        for _ in range(400):
            heading += rng.normal(0, 0.15)
            xy = np.clip(xy + 4 * np.array([np.cos(heading), np.sin(heading)]), 20, size - 20)
            points.append(xy.copy())
        cv2.polylines(mask, [np.round(np.array(points)).astype(np.int32)], False, 1,
                      thickness=int(rng.integers(16, 48)))
        masks.append(np.pad(mask, 1))
    return masks


def main() -> int:
    cv2.setNumThreads(1)
    masks = footprints(8)
    worst = max(abs(float(cv2.distanceTransform(m, cv2.DIST_L2, cv2.DIST_MASK_PRECISE).max())
                    - float(ndimage.distance_transform_edt(m).max())) for m in masks)
    t_cv = best_time(lambda: [cv2.distanceTransform(m, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
                              for m in masks])
    t_sp = best_time(lambda: [ndimage.distance_transform_edt(m) for m in masks])
    print(f"distance transform, {len(masks)} footprints of 802 × 802 px, one thread: "
          f"OpenCV {1e3 * t_cv / len(masks):.2f} ms, scipy {1e3 * t_sp / len(masks):.2f} ms "
          f"per mask: {t_sp / t_cv:.1f}× faster; peaks differ by at most {worst:.1e} px")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
