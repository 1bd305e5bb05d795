"""Colour segmentation, and tracers counted from blobs by how much of the floor they cover.

The HSV bounds of the configuration select the filament and the tracers (after an optional blur,
``blur_px``, for noisy cameras); blobs far smaller than one tracer are dropped as speckle. A
blob of touching tracers is counted from its **coverage**, not its thresholded area: each pixel
around the blob is read as a mixture of the local floor colour and the tracer colour, and the
fractions are summed (:func:`blob_coverage`). That sum is the area the tracers cover, whatever
the blur and wherever the HSV bound cuts their edges. The thresholded area is not: a bound that
cuts inside the edge makes an isolated tracer smaller than its share of a compact cluster, and
a 2 × 3 block of squares then reads as 6.5 tracers (measured on ``tests/render_camera.py``'s
footage; the coverage reads 6.0). One tracer's coverage is measured from the footage's isolated
tracers (:func:`single_tracers`), not taken from the configured size and shape. k-means on the
blob's pixels (OpenCV) then places the tracers. With the number of tracers known
(``n_tracers``), each frame's counts are rounded to that total (:func:`constrained_counts`).
"""

from __future__ import annotations

import math

import cv2
import numba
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


def label_blobs(mask: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """8-connected blobs (OpenCV's block-based BBDT, 3× the default here): count including
    the background, labels (int32, shape of ``mask``), stats (count, 5) and centroids."""
    return cv2.connectedComponentsWithStatsWithAlgorithm(mask, 8, cv2.CV_32S, cv2.CCL_BBDT)


def single_tracers(areas: np.ndarray, nominal_px: float, *, min_blobs: int = 5,
                   min_fraction: float = 0.35) -> np.ndarray | None:
    """Indices of the blobs that are isolated single tracers, robustly: they are the smallest
    common blobs. The 20th percentile of the blobs that are not speckle (at least
    ``min_fraction`` of the nominal area) falls among them; the blobs within −25 % … +50 % of it
    are the singles. None with fewer than ``min_blobs`` blobs or fewer than three singles."""
    areas = np.asarray(areas, dtype=np.float64)
    real = np.nonzero(areas >= min_fraction * nominal_px)[0]
    if len(real) < min_blobs:
        return None
    low = float(np.percentile(areas[real], 20))
    singles = real[(areas[real] >= 0.75 * low) & (areas[real] <= 1.5 * low)]
    return singles if len(singles) >= 3 else None


def frame_colours(frame_bgr: np.ndarray, tracer_mask: np.ndarray, clear: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Median BGR of the clear floor and of the tracers' cores (the mask eroded by a pixel),
    shape (3,) each."""
    floor = np.median(frame_bgr[clear > 0][::7], axis=0)
    core = cv2.erode(tracer_mask, np.ones((3, 3), np.uint8))
    pixels = frame_bgr[core > 0] if np.count_nonzero(core) >= 20 else frame_bgr[tracer_mask > 0]
    return floor.astype(np.float64), np.median(pixels, axis=0).astype(np.float64)


def clear_floor(tracer_mask: np.ndarray, chain_mask: np.ndarray,
                inside: np.ndarray) -> np.ndarray:
    """uint8 mask of floor pixels at least 4 px from any tracer or filament pixel, inside."""
    busy = cv2.dilate(cv2.bitwise_or(tracer_mask, chain_mask), np.ones((9, 9), np.uint8))
    return cv2.bitwise_and(cv2.bitwise_not(busy), inside)


@numba.njit(cache=True)
def _coverage(frame: np.ndarray, labels: np.ndarray, chain: np.ndarray, clear: np.ndarray,
              boxes: np.ndarray, ks: np.ndarray, floor: np.ndarray,
              core: np.ndarray) -> np.ndarray:
    height, width = labels.shape
    out = np.full(len(ks), np.nan)
    floor_grey = (floor[0] + floor[1] + floor[2]) / 3.0
    for j in range(len(ks)):
        k = ks[j]
        x0, y0 = max(boxes[j, 0] - 3, 0), max(boxes[j, 1] - 3, 0)
        x1 = min(boxes[j, 0] + boxes[j, 2] + 3, width)
        y1 = min(boxes[j, 1] + boxes[j, 3] + 3, height)
        # The local floor: clear pixels of the box (else the frame's floor) ...
        s0 = s1 = s2 = 0.0
        n = 0
        for y in range(y0, y1):
            for x in range(x0, x1):
                if clear[y, x]:
                    s0 += frame[y, x, 0]
                    s1 += frame[y, x, 1]
                    s2 += frame[y, x, 2]
                    n += 1
        f0, f1, f2 = floor[0], floor[1], floor[2]
        if n >= 8:
            f0, f1, f2 = s0 / n, s1 / n, s2 / n
        # ... and the tracer colour under the same light.
        light = (f0 + f1 + f2) / 3.0 / floor_grey
        e0, e1, e2 = core[0] * light - f0, core[1] * light - f1, core[2] * light - f2
        ee = e0 * e0 + e1 * e1 + e2 * e2
        if ee < 100.0:  # under 10 grey levels of contrast: no reading
            continue
        total = 0.0
        for y in range(y0, y1):
            for x in range(x0, x1):
                lab = labels[y, x]
                take = lab == k
                if lab == 0 and chain[y, x] == 0:
                    near = False
                    other = False
                    for dy in range(-2, 3):
                        for dx in range(-2, 3):
                            yy, xx = y + dy, x + dx
                            if 0 <= yy < height and 0 <= xx < width:
                                m = labels[yy, xx]
                                if m == k:
                                    near = True
                                elif m != 0 and abs(dy) <= 1 and abs(dx) <= 1:
                                    other = True
                    take = near and not other
                if take:
                    a = ((frame[y, x, 0] - f0) * e0 + (frame[y, x, 1] - f1) * e1
                         + (frame[y, x, 2] - f2) * e2) / ee
                    total += min(max(a, 0.0), 1.0)
        out[j] = total
    return out


def blob_coverage(frame_bgr: np.ndarray, labels: np.ndarray, stats: np.ndarray,
                  ks: np.ndarray, chain_mask: np.ndarray, clear: np.ndarray,
                  floor_bgr: np.ndarray, core_bgr: np.ndarray) -> np.ndarray:
    """Floor area (px²) covered by each blob in ``ks``, from its pixels and those up to 2 px
    around it (not the filament's, not nearer another blob): each pixel's colour p read as the
    fraction α of tracer in a mix of the local floor f (clear pixels of the box) and the tracer
    colour under the same light, α = (p − f)·(c − f)/|c − f|², clipped to [0, 1]. Shape
    (len(ks),); NaN where tracer and floor differ by under 10 grey levels."""
    ks = np.asarray(ks, dtype=np.int64)
    boxes = np.ascontiguousarray(stats[ks, :4], dtype=np.int64)
    return _coverage(frame_bgr, labels, chain_mask, clear, boxes, ks,
                     np.asarray(floor_bgr, np.float64), np.asarray(core_bgr, np.float64))


#: A frame's blobs are rounded to ``n_tracers`` only when their total by area is within this
#: fraction of it (plus two tracers): a few hidden under the filament, not a wrong number.
NEAR_TOTAL = 0.25


def constrained_counts(estimates: np.ndarray, total: int, *, slack: float = 0.9) -> np.ndarray:
    """Whole tracer counts (≥ 1) per blob from their estimates, summing to ``total`` where the
    estimates allow: the most likely rounding, with an estimate's variance taken proportional to
    it (the edge error grows with the blob). Starting from the nearest integers, the cheapest
    steps of ±1 are taken one at a time; a step that would leave a count more than ``slack``
    from its estimate is not taken, so a frame that shows fewer tracers than ``total`` (hidden
    ones) keeps its shortfall."""
    x = np.maximum(np.asarray(estimates, dtype=np.float64), 1e-9)
    n = np.maximum(np.rint(x), 1.0)
    for _ in range(len(x) * 2 + 1):
        diff = total - int(n.sum())
        if diff == 0:
            break
        step = 1.0 if diff > 0 else -1.0
        cost = (2 * step * (n - x) + 1) / x
        allowed = (np.abs(n + step - x) <= slack) & (n + step >= 1)
        if not allowed.any():
            break
        best = int(np.argmin(np.where(allowed, cost, np.inf)))
        n[best] += step
    return n.astype(np.int64)


def _recall(memo: dict, n: int, cx: int, cy: int, centroid: np.ndarray,
            area: float) -> tuple | None:
    """Last frame's split of a blob of ``n`` tracers whose centroid is within ½ px of this one
    and whose area is within 3 %, or None."""
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            hit = memo.get((n, cx + dx, cy + dy))
            if (hit is not None and abs(hit[0] - area) <= 0.03 * area
                    and np.hypot(*(hit[1] - centroid)) <= 0.5):
                return hit
    return None


def _moved(memo: dict, n: int, centroid: np.ndarray, area: float) -> np.ndarray | None:
    """Offsets of last frame's centres from its centroid, for the blob of ``n`` tracers whose
    centroid is within one tracer's width of this one and whose area is within 10 %; else
    None. (Exactly one such blob: two candidates are ambiguous.)"""
    reach = np.sqrt(area / n)
    found = [hit for key, hit in memo.items() if key[0] == n
             and abs(hit[0] - area) <= 0.1 * area and np.hypot(*(hit[1] - centroid)) <= reach]
    return found[0][2] if len(found) == 1 else None


def place_tracers(labels: np.ndarray, stats: np.ndarray, centroids: np.ndarray,
                  counts: np.ndarray, memo: dict | None = None) -> np.ndarray:
    """Tracer centres (column, row) in pixels, shape (Σ counts, 2): a blob's centroid for one
    tracer, k-means (OpenCV, seeded by the label) on its pixels for several, none for 0.

    ``counts`` has one entry per label, the background's first. ``memo`` carries the split
    blobs from one frame to the next: a blob with the same count, its centroid within ½ px and
    its area within 3 % of last frame's is a cluster that has not moved, and keeps its centres
    (shifted with the centroid) instead of a new k-means; the memo is refilled with this
    frame's blobs."""
    out = []
    previous = dict(memo) if memo is not None else {}
    if memo is not None:
        memo.clear()
    for k in np.nonzero(counts)[0]:
        n = int(counts[k])
        if n == 1:
            out.append(centroids[k])
            continue
        area = float(stats[k, cv2.CC_STAT_AREA])
        cx, cy = int(round(centroids[k, 0])), int(round(centroids[k, 1]))
        hit = _recall(previous, n, cx, cy, centroids[k], area)
        if hit is not None:
            out.extend(hit[2] + centroids[k])
            if memo is not None:
                memo[(n, cx, cy)] = (hit[0], centroids[k].copy(), hit[2])
            continue
        x0, y0 = stats[k, cv2.CC_STAT_LEFT], stats[k, cv2.CC_STAT_TOP]
        w, h = stats[k, cv2.CC_STAT_WIDTH], stats[k, cv2.CC_STAT_HEIGHT]
        rows, cols = np.nonzero(labels[y0 : y0 + h, x0 : x0 + w] == k)
        pixels = np.column_stack([cols + x0, rows + y0]).astype(np.float32)
        criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.05)
        moved = _moved(previous, n, centroids[k], area)
        if moved is not None:
            # A cluster pushed since the last frame: one k-means from its last centres.
            start = (moved + centroids[k]).astype(np.float32)
            near = ((pixels[:, None, :] - start[None, :, :]) ** 2).sum(axis=2).argmin(axis=1)
            _, _, centres = cv2.kmeans(pixels, n, near.astype(np.int32).reshape(-1, 1),
                                       criteria, 1, cv2.KMEANS_USE_INITIAL_LABELS)
        else:
            cv2.setRNGSeed(int(k))
            _, _, centres = cv2.kmeans(pixels, n, None, criteria, 4, cv2.KMEANS_PP_CENTERS)
        out.extend(centres)
        if memo is not None:
            memo[(n, cx, cy)] = (area, centroids[k].copy(),
                                 centres.astype(np.float64) - centroids[k])
    return np.array(out, dtype=np.float64).reshape(-1, 2)


#: A blob larger than this many tracers is not a cluster but the tracer bounds catching floor or
#: wall; it is skipped (and reported), not split by k-means into thousands.
MAX_BLOB_TRACERS = 150


class TracerCounter:
    """Counts and places a camera's tracers, frame by frame.

    Until one frame has shown enough isolated tracers (:meth:`measure`), blobs are counted by
    area against ``nominal_area_px``. After it, blobs of one tracer's area are one tracer, and
    larger blobs are counted by coverage against one tracer's measured coverage.

    Args:
        nominal_area_px: The configured tracer's area in pixels (d² or πd²/4).
        n_tracers: Tracers in the arena, when known: each frame's counts are rounded to it.
        min_fraction: Blobs smaller than this fraction of one tracer are noise.
    """

    def __init__(self, nominal_area_px: float, *, n_tracers: int = 0,
                 min_fraction: float = 0.35) -> None:
        self.nominal_area_px = float(nominal_area_px)
        self.n_tracers = int(n_tracers)
        self.min_fraction = min_fraction
        #: Thresholded area of one isolated tracer (px²).
        self.blob_px = self.nominal_area_px
        #: Floor area one tracer covers (px²), measured; None before :meth:`measure`.
        self.cover_px: float | None = None
        self.floor_bgr: np.ndarray | None = None
        self.core_bgr: np.ndarray | None = None
        #: Largest blob skipped as too large to be tracers, in tracers' areas (0: none).
        self.largest_skipped = 0.0
        #: Frames whose blobs held a total too far from ``n_tracers`` to be rounded to it, and
        #: the fewest and most tracers they held by area.
        self.unconstrained_frames = 0
        self._far_totals = [math.inf, 0.0]
        self._memo: dict = {}

    def __repr__(self) -> str:
        return (f"TracerCounter(nominal_area_px={self.nominal_area_px!r}, "
                f"n_tracers={self.n_tracers!r}, min_fraction={self.min_fraction!r})")

    @property
    def tracer_area_px(self) -> float:
        """One tracer's footprint (px²): the measured coverage, else the nominal area."""
        return self.cover_px if self.cover_px is not None else self.nominal_area_px

    def measure(self, frame_bgr: np.ndarray, tracer_mask: np.ndarray, chain_mask: np.ndarray,
                inside: np.ndarray) -> bool:
        """Measure one tracer from this frame's isolated tracers; False when it has too few."""
        _, labels, stats, _ = label_blobs(tracer_mask)
        areas = stats[1:, cv2.CC_STAT_AREA].astype(np.float64)
        singles = single_tracers(areas, self.nominal_area_px, min_fraction=self.min_fraction)
        if singles is None:
            return False
        clear = clear_floor(tracer_mask, chain_mask, inside)
        if np.count_nonzero(clear) < 100:
            return False
        self.floor_bgr, self.core_bgr = frame_colours(frame_bgr, tracer_mask, clear)
        self.blob_px = float(np.median(areas[singles]))
        cover = blob_coverage(frame_bgr, labels, stats, singles + 1, chain_mask, clear,
                              self.floor_bgr, self.core_bgr)
        cover = cover[np.isfinite(cover)]
        # Without colour contrast, the thresholded area stands in for the coverage.
        self.cover_px = float(np.median(cover)) if len(cover) >= 3 else self.blob_px
        return True

    def estimates(self, frame_bgr: np.ndarray, labels: np.ndarray, stats: np.ndarray,
                  chain_mask: np.ndarray, inside: np.ndarray, tracer_mask: np.ndarray
                  ) -> np.ndarray:
        """Tracers per label (the background's first, 0), as real numbers."""
        area = stats[:, cv2.CC_STAT_AREA].astype(np.float64)
        x = area / self.blob_px
        x[0] = 0.0
        x[area < self.min_fraction * self.blob_px] = 0.0
        several = np.nonzero(x >= 1.5)[0]
        several = several[several > 0]
        if (len(several) and self.cover_px is not None and self.floor_bgr is not None
                and self.core_bgr is not None):
            clear = clear_floor(tracer_mask, chain_mask, inside)
            cover = blob_coverage(frame_bgr, labels, stats, several, chain_mask, clear,
                                  self.floor_bgr, self.core_bgr)
            ok = np.isfinite(cover)
            x[several[ok]] = cover[ok] / self.cover_px
        return x

    def centres(self, frame_bgr: np.ndarray, tracer_mask: np.ndarray, chain_mask: np.ndarray,
                inside: np.ndarray) -> np.ndarray:
        """Tracer centres (column, row) in pixels, shape (n, 2)."""
        _, labels, stats, centroids = label_blobs(tracer_mask)
        x = self.estimates(frame_bgr, labels, stats, chain_mask, inside, tracer_mask)
        huge = x > MAX_BLOB_TRACERS
        if huge.any():
            self.largest_skipped = max(self.largest_skipped, float(x[huge].max()))
            x[huge] = 0.0
        real = np.nonzero(x > 0)[0]
        counts = np.zeros(len(x), dtype=np.int64)
        total = float(x[real].sum())
        near = abs(total - self.n_tracers) <= NEAR_TOTAL * self.n_tracers + 2
        if self.n_tracers and len(real) and near:
            counts[real] = constrained_counts(x[real], self.n_tracers)
        else:
            if self.n_tracers and len(real):
                self.unconstrained_frames += 1
                self._far_totals = [min(self._far_totals[0], total),
                                    max(self._far_totals[1], total)]
            counts[real] = np.maximum(np.rint(x[real]), 1)
        return place_tracers(labels, stats, centroids, counts, self._memo)

    @property
    def note(self) -> str | None:
        """One line when some frames were too far from ``n_tracers`` to be rounded to it."""
        if not self.unconstrained_frames:
            return None
        low, high = self._far_totals
        held = f"{low:.0f}" if round(low) == round(high) else f"{low:.0f}–{high:.0f}"
        return (f"in {self.unconstrained_frames} frame(s) the blobs hold {held} tracers by area, "
                f"far from the configured n_tracers {self.n_tracers} (more than "
                f"{NEAR_TOTAL:.0%} + 2 off): those frames are counted blob by blob, not rounded "
                "to it (check n_tracers)")
