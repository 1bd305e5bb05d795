"""Colour segmentation and tracers from blobs, with touching tracers split into individuals.

The HSV bounds of the configuration select the filament and the tracers (after an optional blur,
``blur_px``, for noisy cameras); blobs far smaller than one tracer are dropped as speckle. A
blob of touching tracers counts as round(area / one tracer's area) tracers, and k-means on its
pixels (OpenCV) places them, so that a cluster of three touching grains is three tracers, not
one. One tracer's area is measured from the footage (:func:`measured_tracer_area`), not taken
from the configured size and shape: a digitised footprint covers more pixels than its nominal
area (a 14 px disc 1.10×, a 14 px square 1.15×), and that excess, summed over a cluster of six,
adds a tracer; a wrong shape or size in the configuration would do worse.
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


def blob_areas(mask: np.ndarray) -> np.ndarray:
    """Pixel areas of the mask's 8-connected blobs, shape (n,)."""
    _, _, stats, _ = cv2.connectedComponentsWithStatsWithAlgorithm(mask, 8, cv2.CV_32S,
                                                                    cv2.CCL_BBDT)
    return stats[1:, cv2.CC_STAT_AREA].astype(np.float64)


def measured_tracer_area(areas: np.ndarray, nominal_px: float, *, min_blobs: int = 5,
                         min_fraction: float = 0.35) -> float | None:
    """One tracer's footprint (px²) from the blob areas of a frame, robustly: the isolated
    tracers are the smallest common blobs. The 20th percentile of the blobs that are not
    speckle (at least ``min_fraction`` of the nominal area) falls among them; the median of the
    blobs within −25 % … +50 % of it is the area. None with fewer than ``min_blobs`` blobs or
    fewer than three singles."""
    areas = np.asarray(areas, dtype=np.float64)
    areas = areas[areas >= min_fraction * nominal_px]
    if len(areas) < min_blobs:
        return None
    low = float(np.percentile(areas, 20))
    singles = areas[(areas >= 0.75 * low) & (areas <= 1.5 * low)]
    if len(singles) < 3:
        return None
    return float(np.median(singles))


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
