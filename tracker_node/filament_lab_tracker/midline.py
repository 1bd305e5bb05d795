"""The filament's midline: skeleton of its mask, longest path end to end, resampled to N points.

Gaps between separate bots are closed first (a morphological closing of about half the width);
the skeleton (scikit-image; ``cv2.ximgproc`` is absent here) becomes a pixel graph whose longest
geodesic path (scipy.sparse.csgraph, two sweeps) is the backbone. The path is resampled to
``n_beads`` points equally spaced in arc length. A filament touching itself closes the skeleton
into a loop; the previous midline, slid along itself and snapped onto the skeleton, stands in.
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree
from skimage.morphology import skeletonize

_OFFSETS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def midline(mask: np.ndarray, n_beads: int, *, close_px: int,
            previous: np.ndarray | None = None, advance_px: float = 0.0,
            ) -> tuple[np.ndarray | None, bool]:
    """Ordered midline (column, row) in pixels, shape (n_beads, 2), or None if no filament; and
    whether the filament touched itself (the midline then follows the previous one).

    Only the bounding box of the mask (plus the closing's reach) is processed. When the
    filament touches itself its skeleton closes into a loop and the longest path covers only
    part of it (shorter than 0.8 of the previous midline). Then the ``previous`` midline is
    moved ``advance_px`` along itself (towards its first point when positive; an active
    filament moves along its own contour), so that an end hidden in the contact keeps moving
    instead of staying where it was last seen, and snapped sideways onto the skeleton.
    """
    points = cv2.findNonZero(mask)
    if points is None:
        return None, False
    bx, by, bw, bh = cv2.boundingRect(points)
    pad = close_px + 2
    ox, oy = max(bx - pad, 0), max(by - pad, 0)
    mask = mask[oy : by + bh + pad, ox : bx + bw + pad]
    mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    if close_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (close_px | 1, close_px | 1))
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
    count, labels, stats, _ = cv2.connectedComponentsWithStatsWithAlgorithm(
        mask, 8, cv2.CV_32S, cv2.CCL_BBDT)  # block-based: 3× the default here
    if count < 2:
        return None, False
    biggest = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    x0, y0 = stats[biggest, cv2.CC_STAT_LEFT], stats[biggest, cv2.CC_STAT_TOP]
    w, h = stats[biggest, cv2.CC_STAT_WIDTH], stats[biggest, cv2.CC_STAT_HEIGHT]
    blob = np.pad(labels[y0 : y0 + h, x0 : x0 + w] == biggest, 1)
    skeleton = skeletonize(blob)
    rows, cols = np.nonzero(skeleton)
    if len(rows) < 2:
        return None, False
    path = _longest_path(rows, cols, skeleton.shape)
    offset = np.array([x0 - 1 + ox, y0 - 1 + oy], dtype=np.float64)
    points = np.column_stack([cols[path], rows[path]]).astype(np.float64) + offset
    touching = (previous is not None
                and polyline_length(points) < 0.8 * polyline_length(previous))
    if touching and previous is not None:
        every = np.column_stack([cols, rows]).astype(np.float64) + offset
        points = _snap(advance(previous, advance_px), every)
    return resample(points, n_beads), touching


def polyline_length(points: np.ndarray) -> float:
    """Length of a polyline, shape (n, 2), in its units."""
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def _snap(guide: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """The guide moved sideways (along its normals) onto the nearest skeleton pixels.

    Where the body touches itself the skeleton cannot say where along it each part is, only
    where the body lies across; so the guide keeps its length and its positions along the
    body (predicted), and takes its sideways position from the image.
    """
    fine = resample(guide, 4 * len(guide))
    tangent = np.gradient(fine, axis=0)
    tangent /= np.maximum(np.hypot(*tangent.T), 1e-12)[:, None]
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    nearest = pixels[cKDTree(pixels).query(fine)[1]]
    offset = ((nearest - fine) * normal).sum(axis=1)
    return fine + offset[:, None] * normal


def advance(points: np.ndarray, delta_px: float) -> np.ndarray:
    """A polyline slid ``delta_px`` along itself: towards its first point when positive.

    The leading end continues as an arc of the curvature of its last few segments; the
    trailing end is cut by the same length, so the length is kept.
    """
    if delta_px < 0:
        return advance(points[::-1], -delta_px)[::-1]
    n = len(points)
    line = resample(points, max(4 * n, 16))
    step = polyline_length(line) / (len(line) - 1)
    if delta_px == 0 or step == 0:
        return points
    forward = line[:-1] - line[1:]  # segment directions towards the first point
    heading = np.unwrap(np.arctan2(forward[:, 1], forward[:, 0]))
    k = min(4, len(heading) - 1)
    turn = (heading[0] - heading[k]) / k  # rad per step, continuing the end's curvature
    steps = int(np.ceil(delta_px / step))
    angles = heading[0] + turn * np.arange(1, steps + 1)
    ahead = line[0] + np.cumsum(step * np.column_stack([np.cos(angles), np.sin(angles)]), axis=0)
    full = np.vstack([ahead[::-1], line])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(full, axis=0).T))])
    start = steps * step - delta_px
    target = np.linspace(start, start + polyline_length(line), n)
    return np.column_stack([np.interp(target, arc, full[:, 0]),
                            np.interp(target, arc, full[:, 1])])


def _longest_path(rows: np.ndarray, cols: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Longest geodesic path through the skeleton (two Dijkstra sweeps)."""
    index = -np.ones(shape, dtype=np.int64)
    index[rows, cols] = np.arange(len(rows))
    src, dst, weight = [], [], []
    for dr, dc in _OFFSETS:
        r2, c2 = rows + dr, cols + dc
        ok = (r2 >= 0) & (r2 < shape[0]) & (c2 >= 0) & (c2 < shape[1])
        nb = np.full(len(rows), -1)
        nb[ok] = index[r2[ok], c2[ok]]
        hit = nb >= 0
        src.append(np.nonzero(hit)[0])
        dst.append(nb[hit])
        weight.append(np.full(hit.sum(), np.hypot(dr, dc)))
    graph = coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))),
                       shape=(len(rows), len(rows))).tocsr()
    first = dijkstra(graph, indices=0)
    a = int(np.argmax(np.where(np.isfinite(first), first, -1)))
    dist, pred = dijkstra(graph, indices=a, return_predecessors=True)
    b = int(np.argmax(np.where(np.isfinite(dist), dist, -1)))
    path = [b]
    while path[-1] != a:
        path.append(int(pred[path[-1]]))
    return np.array(path[::-1])


def resample(points: np.ndarray, n: int) -> np.ndarray:
    """``n`` points equally spaced in arc length along a polyline, shape (n, 2)."""
    seg = np.hypot(*np.diff(points, axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    target = np.linspace(0, arc[-1], n)
    return np.column_stack([np.interp(target, arc, points[:, 0]),
                            np.interp(target, arc, points[:, 1])])
