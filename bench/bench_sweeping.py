"""Sweeping model at L = 100, N_t = 800 (w = 5) with the cluster count after every sweep.

End to end through the Python API (one Numba call, result arrays). The baseline is the same
model in vectorised numpy (each sweep moves all lines at once) with scipy.ndimage.label for the
clusters and scipy's connected_components for the periodic merge; it is first checked sweep for
sweep against the model, then timed on fewer sweeps in the same run. Target: at least 40 000
sweeps/s.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from filament_lab_sim.sweeping import count_clusters, run_sweeping, sweep_once
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

L, NT, W, SWEEPS, BASELINE_SWEEPS = 100, 800, 5, 200_000, 3_000


def numpy_sweep(grid: np.ndarray, x: int, vertical: bool) -> None:
    """One sweep of the SI rule on a boolean grid (first axis = x), all lines at once: the
    band's tracers lifted, then placed in the first free cells outward (left movers first, as
    the model does), found by a cumulative count of free cells along each line."""
    g = grid if vertical else grid.T
    outside = L - (2 * W + 1)
    for offsets, start, step in ((np.arange(-(W - 1), 0), x - W - 1, -1),
                                 (np.arange(0, W), x + W + 1, 1)):
        rows = (x + offsets) % L
        movers = g[rows].sum(axis=0)
        g[rows] = False
        targets = (start + step * np.arange(outside)) % L
        free = ~g[targets]
        g[targets] |= free & (np.cumsum(free, axis=0) <= movers)


def periodic_cluster_count(grid: np.ndarray) -> int:
    """scipy.ndimage.label (4-connectivity), the labels meeting across opposite edges merged by
    scipy's connected_components."""
    labels, n = ndimage.label(grid)
    edges = np.vstack([np.column_stack([labels[0], labels[-1]]),
                       np.column_stack([labels[:, 0], labels[:, -1]])])
    edges = edges[(edges > 0).all(axis=1)] - 1
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    return int(connected_components(graph, directed=False)[0])


def numpy_sweeping(n_sweeps: int, seed: int = 0) -> np.ndarray:
    """The model in vectorised numpy + scipy: the fair baseline."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((L, L), bool)
    grid.flat[rng.choice(L * L, NT, replace=False)] = True
    counts = np.empty(n_sweeps + 1, int)
    counts[0] = periodic_cluster_count(grid)
    for k in range(n_sweeps):
        numpy_sweep(grid, int(rng.integers(L)), bool(rng.integers(2) == 0))
        counts[k + 1] = periodic_cluster_count(grid)
    return counts


def check_baseline(n_sweeps: int = 300, seed: int = 5) -> None:
    """The baseline is the same model: sweep for sweep equal to sim_node's sweep_once, counts
    equal to its count_clusters."""
    rng = np.random.default_rng(seed)
    grid = np.zeros((L, L), bool)
    grid.flat[rng.choice(L * L, NT, replace=False)] = True
    cells = np.argwhere(grid)
    for _ in range(n_sweeps):
        x, vertical = int(rng.integers(L)), bool(rng.integers(2) == 0)
        numpy_sweep(grid, x, vertical)
        cells = sweep_once(cells, L=L, w=W, vertical=vertical, x=x)
        expected = np.zeros_like(grid)
        expected[cells[:, 0], cells[:, 1]] = True
        assert np.array_equal(grid, expected), "the baseline is not the model"
        assert periodic_cluster_count(grid) == count_clusters(cells, L=L)


def main() -> int:
    run_sweeping(L=L, n_tracers=NT, w=W, n_sweeps=10)  # JIT cache
    check_baseline()
    start = time.perf_counter()
    result = run_sweeping(L=L, n_tracers=NT, w=W, n_sweeps=SWEEPS, seed=1)
    ours = SWEEPS / (time.perf_counter() - start)
    start = time.perf_counter()
    numpy_sweeping(BASELINE_SWEEPS)
    theirs = BASELINE_SWEEPS / (time.perf_counter() - start)
    print(f"filament-lab run_sweeping:  {ours:9.0f} sweeps/s (final ⟨s⟩ = "
          f"{result.mean_cluster_size[-1]:.1f})")
    print(f"vectorised numpy + scipy:   {theirs:9.0f} sweeps/s")
    print(f"ratio: {ours / theirs:.0f}x (target >= 40 000 sweeps/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
