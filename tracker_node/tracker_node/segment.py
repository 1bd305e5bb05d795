"""Colour segmentation and tracers from blobs, with touching tracers split into individuals.

The HSV bounds of the configuration select the filament and the tracers (after an optional blur,
``blur_px``, for noisy cameras); blobs far smaller than one tracer are dropped as speckle. A
blob of touching tracers counts as round(area / one tracer's area) tracers, and k-means on its
pixels (OpenCV) places them, so that a cluster of three touching grains is three tracers, not
one.
"""

from __future__ import annotations

import cv2
import numpy as np


def to_hsv(frame_bgr: np.ndarray, *, blur_px: int = 0) -> np.ndarray:
    """The frame in HSV, once per frame, optionally after a Gaussian blur for noisy cameras."""
    if blur_px > 1:
        frame_bgr = cv2.GaussianBlur(frame_bgr, (blur_px | 1, blur_px | 1), 0)
    return cv2.cvtColor(frame_bgr, cv2.COLOR_BGR2HSV)


def hsv_mask(hsv: np.ndarray, bounds: tuple, *, inside: np.ndarray | None = None) -> np.ndarray:
    """uint8 mask (0/255) of pixels within the HSV ``bounds`` = (lower, upper)."""
    mask = cv2.inRange(hsv, np.array(bounds[0], np.uint8), np.array(bounds[1], np.uint8))
    return mask if inside is None else cv2.bitwise_and(mask, inside)


def tracer_centres(mask: np.ndarray, tracer_area_px: float, *,
                   min_fraction: float = 0.35) -> np.ndarray:
    """Tracer centres (column, row) in pixels, shape (n, 2).

    Args:
        mask: Tracer mask.
        tracer_area_px: Area of one tracer's footprint (px²).
        min_fraction: Blobs smaller than this fraction of one tracer are noise.
    """
    count, labels, stats, centroids = cv2.connectedComponentsWithStatsWithAlgorithm(
        mask, 8, cv2.CV_32S, cv2.CCL_BBDT)  # block-based: 3× the default here
    out = []
    for k in range(1, count):
        area = stats[k, cv2.CC_STAT_AREA]
        if area < min_fraction * tracer_area_px:
            continue
        n = max(1, int(round(area / tracer_area_px)))
        if n == 1:
            out.append(centroids[k])
            continue
        x0, y0 = stats[k, cv2.CC_STAT_LEFT], stats[k, cv2.CC_STAT_TOP]
        w, h = stats[k, cv2.CC_STAT_WIDTH], stats[k, cv2.CC_STAT_HEIGHT]
        rows, cols = np.nonzero(labels[y0 : y0 + h, x0 : x0 + w] == k)
        pixels = np.column_stack([cols + x0, rows + y0]).astype(np.float32)
        cv2.setRNGSeed(k)
        criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.05)
        _, _, centres = cv2.kmeans(pixels, n, None, criteria, 1, cv2.KMEANS_PP_CENTERS)
        out.extend(centres)
    return np.array(out, dtype=np.float64).reshape(-1, 2)
