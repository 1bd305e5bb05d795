"""Tracer clusters: connected components of the pair graph under the design's link rule.

Two tracers are linked when their centre distance is below ``link_factor × tracer_diameter``;
a cluster is a connected component, singletons included. The search is a Numba cell list with
union–find (linear in the number of tracers); tests check it against scipy's cKDTree and
``connected_components``.
"""

from __future__ import annotations

import numba
import numpy as np

from .defaults import DEFAULT_LINK_FACTOR


@numba.njit(cache=True)
def _find(parent: np.ndarray, i: int) -> int:
    root = i
    while parent[root] != root:
        root = parent[root]
    while parent[i] != root:
        nxt = parent[i]
        parent[i] = root
        i = nxt
    return root


@numba.njit(cache=True)
def _cluster_labels(xy: np.ndarray, radius: float) -> np.ndarray:
    """Labels 0..k−1 in order of first appearance; pairs closer than ``radius`` share one."""
    n = xy.shape[0]
    labels = np.empty(n, dtype=np.int64)
    if n == 0:
        return labels
    xmin, ymin = xy[0, 0], xy[0, 1]
    xmax, ymax = xmin, ymin
    for i in range(n):
        xmin = min(xmin, xy[i, 0])
        xmax = max(xmax, xy[i, 0])
        ymin = min(ymin, xy[i, 1])
        ymax = max(ymax, xy[i, 1])
    # At least one link radius per cell, so every linked pair sits in adjacent cells.
    nx = max(min(int((xmax - xmin) / radius), 4096), 1)
    ny = max(min(int((ymax - ymin) / radius), 4096), 1)
    cell_x = max((xmax - xmin) / nx, radius)
    cell_y = max((ymax - ymin) / ny, radius)
    cell = np.empty(n, dtype=np.int64)
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    for i in range(n):
        cx = min(int((xy[i, 0] - xmin) / cell_x), nx - 1)
        cy = min(int((xy[i, 1] - ymin) / cell_y), ny - 1)
        cell[i] = cx * ny + cy
        start[cell[i] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[cell[i]]] = i
        fill[cell[i]] += 1
    parent = np.arange(n)
    r2 = radius * radius
    for i in range(n):
        cx, cy = cell[i] // ny, cell[i] % ny
        for ox in range(max(cx - 1, 0), min(cx + 2, nx)):
            for oy in range(max(cy - 1, 0), min(cy + 2, ny)):
                c = ox * ny + oy
                for k in range(start[c], start[c + 1]):
                    j = order[k]
                    if j <= i:
                        continue
                    dx = xy[i, 0] - xy[j, 0]
                    dy = xy[i, 1] - xy[j, 1]
                    if dx * dx + dy * dy < r2:
                        ri, rj = _find(parent, i), _find(parent, j)
                        if ri != rj:
                            parent[max(ri, rj)] = min(ri, rj)
    remap = np.full(n, -1, dtype=np.int64)
    k = 0
    for i in range(n):
        root = _find(parent, i)
        if remap[root] < 0:
            remap[root] = k
            k += 1
        labels[i] = remap[root]
    return labels


class Clusters:
    """Clusters of tracers in one frame (freud style: ``compute()`` returns ``self``).

    Args:
        tracer_diameter_m: Tracer diameter d_p (m).
        link_factor: Tracers closer than ``link_factor × d_p`` are linked (design default 1.2).
    """

    def __init__(self, tracer_diameter_m: float, *,
                 link_factor: float = DEFAULT_LINK_FACTOR) -> None:
        if not tracer_diameter_m > 0 or not link_factor > 0:
            raise ValueError("tracer_diameter_m and link_factor must be positive")
        self.tracer_diameter_m = float(tracer_diameter_m)
        self.link_factor = float(link_factor)
        self._labels = np.empty(0, dtype=np.int64)
        self._sizes = np.empty(0, dtype=np.int64)

    def __repr__(self) -> str:
        return (
            f"Clusters(tracer_diameter_m={self.tracer_diameter_m!r}, "
            f"link_factor={self.link_factor!r})"
        )

    @property
    def link_distance_m(self) -> float:
        """Centre distance below which two tracers are linked (m)."""
        return self.link_factor * self.tracer_diameter_m

    def compute(self, tracers_m: np.ndarray) -> Clusters:
        """Find the clusters of one frame.

        Args:
            tracers_m: Tracer centres, shape (N_t, 2), m.
        """
        xy = np.ascontiguousarray(tracers_m, dtype=np.float64).reshape(-1, 2)
        self._labels = _cluster_labels(xy, self.link_distance_m)
        self._sizes = np.bincount(self._labels) if len(xy) else np.empty(0, dtype=np.int64)
        return self

    @property
    def labels(self) -> np.ndarray:
        """Cluster index of each tracer, shape (N_t,), ints 0..n_clusters−1 by first appearance."""
        return self._labels

    @property
    def sizes(self) -> np.ndarray:
        """Number of tracers s in each cluster, shape (n_clusters,)."""
        return self._sizes

    @property
    def n_clusters(self) -> int:
        """Number of clusters (singletons included)."""
        return len(self._sizes)

    @property
    def mean_size(self) -> float:
        """⟨s⟩ = Σ s P(s) = N_t / number of clusters; NaN without tracers."""
        return float(len(self._labels) / len(self._sizes)) if len(self._sizes) else float("nan")

    def size_counts(self, max_size: int | None = None) -> np.ndarray:
        """Number of clusters of each size, index s = 0..max_size (index 0 is always 0)."""
        top = int(self._sizes.max()) if len(self._sizes) else 0
        counts = np.bincount(self._sizes, minlength=(max_size or top) + 1)
        return counts if max_size is None else counts[: max_size + 1]
