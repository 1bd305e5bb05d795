"""The sweep width W: the widest circle inscribed in a filament's footprint.

Pinned definition (design): rasterise the filament, its midline thickened to its width, over
consecutive frames until its centre of mass has travelled one contour length; W is the diameter
of the largest circle inscribed in that footprint (OpenCV's exact Euclidean distance
transform);
report the median over all such windows. Windows follow one another without overlap. Frames
are rasterised as they arrive (Numba), so memory is one grid whatever the window length.
"""

from __future__ import annotations

from collections import deque

import cv2
import numba
import numpy as np

PIXELS_PER_WIDTH = 16


#: Largest raster side (pixels): beyond it the pixel grows (16 MB of uint8 at most).
MAX_PIXELS = 4096
#: Fewest raster pixels across the filament's width for W to be given (±½ pixel: ±12 %).
MIN_PIXELS_PER_WIDTH = 4


@numba.njit(cache=True)
def _rasterise(grid: np.ndarray, beads: np.ndarray, x0: float, y0: float, pixel: float,
               radius: float, bbox: np.ndarray) -> None:
    """Set every pixel whose centre lies within ``radius`` of the chain's polyline.

    Each segment thickened by ``radius`` is a convex capsule, so a pixel row meets it in one
    interval: the union of the rows' intervals through the two end discs and the rectangle.
    """
    ny, nx = grid.shape
    m = beads.shape[0]
    for seg in range(max(m - 1, 1)):
        ax, ay = beads[seg, 0], beads[seg, 1]
        bx, by = (beads[seg + 1, 0], beads[seg + 1, 1]) if m > 1 else (ax, ay)
        ex, ey = bx - ax, by - ay
        length = np.sqrt(ex * ex + ey * ey)
        # Rows as floats, clamped to the grid before int(): a float past int64 (a corrupted
        # 1e154 m) converts to anything, and made this loop run for ever.
        row_lo = (min(ay, by) - radius - y0) / pixel - 0.5
        row_hi = (max(ay, by) + radius - y0) / pixel - 0.5
        if not (row_hi >= 0.0 and row_lo <= ny - 1.0):  # off the grid, or not a number
            continue
        j0 = int(np.ceil(max(row_lo, 0.0)))
        j1 = int(np.floor(min(row_hi, ny - 1.0)))
        for j in range(j0, j1 + 1):
            py = y0 + (j + 0.5) * pixel
            lo, hi = np.inf, -np.inf
            for cx, cy in ((ax, ay), (bx, by)):
                h2 = radius * radius - (py - cy) * (py - cy)
                if h2 >= 0:
                    h = np.sqrt(h2)
                    lo, hi = min(lo, cx - h), max(hi, cx + h)
            if length > 0:
                ux, uy = ex / length, ey / length
                # Along the segment: 0 ≤ (x − ax)·ux + (py − ay)·uy ≤ length.
                # Across it: |(x − ax)·uy − (py − ay)·ux| ≤ radius.
                r_lo, r_hi = -np.inf, np.inf
                for coef, const, low, high in ((ux, (py - ay) * uy, 0.0, length),
                                               (uy, -(py - ay) * ux, -radius, radius)):
                    if abs(coef) < 1e-15:
                        if not low <= const <= high:
                            r_lo, r_hi = np.inf, -np.inf
                    else:
                        t0 = (low - const) / coef
                        t1 = (high - const) / coef
                        r_lo = max(r_lo, min(t0, t1))
                        r_hi = min(r_hi, max(t0, t1))
                if r_lo <= r_hi:
                    lo, hi = min(lo, ax + r_lo), max(hi, ax + r_hi)
            if lo > hi:
                continue
            col_lo = (lo - x0) / pixel - 0.5
            col_hi = (hi - x0) / pixel - 0.5
            if not (col_hi >= 0.0 and col_lo <= nx - 1.0):
                continue
            i0 = int(np.ceil(max(col_lo, 0.0)))
            i1 = int(np.floor(min(col_hi, nx - 1.0)))
            if i0 > i1:
                continue
            grid[j, i0 : i1 + 1] = 1
            bbox[0] = min(bbox[0], i0)
            bbox[1] = max(bbox[1], i1)
            bbox[2] = min(bbox[2], j)
            bbox[3] = max(bbox[3], j)


def inscribed_diameter(mask: np.ndarray, pixel_m: float) -> float:
    """Diameter (m) of the largest disc inside a binary mask, from the distance transform.

    The transform is the distance from a pixel centre to the nearest empty pixel centre: across
    a band n pixels wide it peaks at n/2 (n even) or (n + 1)/2 (n odd); taking 2·(peak − ¼)
    pixels centres the error on ±½ pixel.
    """
    if not mask.any():
        return 0.0
    padded = np.pad(mask.astype(np.uint8), 1)
    peak = cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_PRECISE).max()
    return float(2.0 * (peak - 0.25) * pixel_m)


class SweepWidth:
    """Footprint widths W over windows of one contour length of centre-of-mass travel (or of a
    fixed time).

    The paper closes a window three ways: when the filament has traversed its contour length
    (.tex lines 250 and 937: the default), over the time the filament takes to cross the arena
    (line 165: pass the arena diameter as the travel) and over an interval t* (line 947: pass
    ``window_s``).

    Args:
        bead_diameter_m: Filament width (m).
        contour_length_m: ℓ_c (m): the centre-of-mass travel that closes a window.
        extent_m: Half-size of the square grid around the arena centre (m); positions beyond
            it are clipped out of the footprint.
        pixel_m: Raster pixel (m); the width over 16 by default.
        max_windows: Keep only the latest this many widths (a rolling median for live use);
            None keeps all.
        window_s: Close windows after this much time (s) instead of after a travel; the frames'
            times are then passed to :meth:`push`.
    """

    def __init__(self, bead_diameter_m: float, contour_length_m: float, extent_m: float, *,
                 pixel_m: float | None = None, max_windows: int | None = None,
                 window_s: float | None = None) -> None:
        self.bead_diameter_m = float(bead_diameter_m)
        self.contour_length_m = float(contour_length_m)
        self.extent_m = float(extent_m)
        self.pixel_m = float(pixel_m or bead_diameter_m / PIXELS_PER_WIDTH)
        span = 2 * (self.extent_m + self.bead_diameter_m)
        if not span / self.pixel_m <= MAX_PIXELS:  # an arena of thousands of widths: coarser
            self.pixel_m = span / MAX_PIXELS
        n = int(np.ceil(span / self.pixel_m)) + 2
        self._origin = -(self.extent_m + self.bead_diameter_m) - self.pixel_m
        self._grid = np.zeros((n, n), dtype=np.uint8)
        self._bbox = np.array([n, -1, n, -1], dtype=np.int64)
        self._travel = 0.0
        self._last_com: np.ndarray | None = None
        self.window_s = window_s
        self._opened_s: float | None = None
        self.max_windows = max_windows
        self.widths_m: deque[float] = deque(maxlen=max_windows)
        self.n_windows = 0

    def __repr__(self) -> str:
        return (
            f"SweepWidth(bead_diameter_m={self.bead_diameter_m!r}, "
            f"contour_length_m={self.contour_length_m!r}, extent_m={self.extent_m!r}, "
            f"pixel_m={self.pixel_m!r}, max_windows={self.max_windows!r}, "
            f"window_s={self.window_s!r})"
        )

    def push(self, beads_m: np.ndarray, com_m: np.ndarray | None = None,
             t_s: float | None = None) -> None:
        """Add one frame's chain, shape (N, 2), m (``com_m``: its centre of mass, if known;
        ``t_s``: its time (s), needed with ``window_s``)."""
        if len(beads_m) == 0:
            return
        if self.window_s is not None:
            if t_s is None:
                raise ValueError("a SweepWidth with window_s needs each frame's time")
            if self._opened_s is None:
                self._opened_s = t_s
            _rasterise(self._grid, beads_m, self._origin, self._origin, self.pixel_m,
                       self.bead_diameter_m / 2, self._bbox)
            if t_s - self._opened_s >= self.window_s:
                self._close_window()
                self._opened_s = t_s
                _rasterise(self._grid, beads_m, self._origin, self._origin, self.pixel_m,
                           self.bead_diameter_m / 2, self._bbox)
            return
        com = beads_m.mean(axis=0) if com_m is None else com_m
        if self._last_com is not None:
            self._travel += float(np.hypot(*(com - self._last_com)))
        self._last_com = com
        _rasterise(self._grid, beads_m, self._origin, self._origin, self.pixel_m,
                   self.bead_diameter_m / 2, self._bbox)
        if self._travel >= self.contour_length_m > 0:
            self._close_window()
            _rasterise(self._grid, beads_m, self._origin, self._origin, self.pixel_m,
                       self.bead_diameter_m / 2, self._bbox)

    def compute(self, beads_m: np.ndarray) -> SweepWidth:
        """Push frames, shape (n_frames, N, 2), m; returns ``self``."""
        for frame in np.asarray(beads_m, dtype=np.float64):
            self.push(frame)
        return self

    def _close_window(self) -> None:
        i0, i1, j0, j1 = self._bbox
        window = self._grid[j0 : j1 + 1, i0 : i1 + 1]
        self.widths_m.append(inscribed_diameter(window, self.pixel_m))
        self.n_windows += 1
        window[:] = 0
        self._bbox[:] = (self._grid.shape[1], -1, self._grid.shape[0], -1)
        self._travel = 0.0

    def footprint(self) -> np.ndarray:
        """The footprint of the open window, a binary image (rows = y), for plots."""
        return self._grid.copy()

    @property
    def median_m(self) -> float | None:
        """Median W over the closed (latest ``max_windows``) windows (m); None if none closed,
        or if the raster cannot resolve the filament's width (:attr:`withheld`)."""
        if self.withheld or not self.widths_m:
            return None
        return float(np.median(self.widths_m))

    @property
    def withheld(self) -> str | None:
        """Why W is not given although windows may close: a raster pixel coarser than a
        quarter of the filament's width (an arena of more than 4096/4 widths, such as an
        ``/arena`` in the wrong unit) measures widths in whole pixels larger than W itself."""
        per_width = self.bead_diameter_m / self.pixel_m
        if per_width >= MIN_PIXELS_PER_WIDTH:
            return None
        return (f"the arena is {2 * self.extent_m / self.bead_diameter_m:.3g} filament widths "
                f"across: its {MAX_PIXELS}-pixel raster gives {per_width:.2g} pixels per width, "
                f"fewer than the {MIN_PIXELS_PER_WIDTH} W needs")
