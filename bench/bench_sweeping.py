"""Sweeping model at L = 100, N_t = 800 (w = 5) with the cluster count after every sweep.

End to end through the Python API (one Numba call, result arrays). The baseline is the same
model written as a plain-numpy loop (scipy.ndimage.label for the clusters, periodic edges
merged), timed on fewer sweeps in the same run. Target: at least 40 000 sweeps/s.
"""

from __future__ import annotations

import sys
import time

import numpy as np
from scipy import ndimage
from sim_node.sweeping import run_sweeping

L, NT, W, SWEEPS, BASELINE_SWEEPS = 100, 800, 5, 200_000, 300


def numpy_sweeping(n_sweeps: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    grid = np.zeros((L, L), bool)
    grid.flat[rng.choice(L * L, NT, replace=False)] = True
    counts = np.empty(n_sweeps + 1, int)
    counts[0] = _periodic_label(grid)
    outside = L - (2 * W + 1)
    for k in range(n_sweeps):
        x, vertical = rng.integers(L), rng.integers(2) == 0
        g = grid if vertical else grid.T
        for line in range(L):
            column = g[:, line]
            for offsets, start, step in ((range(-(W - 1), 0), x - W - 1, -1),
                                         (range(0, W), x + W + 1, 1)):
                cells = [(x + d) % L for d in offsets if column[(x + d) % L]]
                column[cells] = False
                for _ in cells:
                    for o in range(outside):
                        c = (start + step * o) % L
                        if not column[c]:
                            column[c] = True
                            break
        counts[k + 1] = _periodic_label(grid)
    return counts


def _periodic_label(grid: np.ndarray) -> int:
    labels, n = ndimage.label(grid)
    parent = np.arange(n + 1)
    for a, b in zip(np.concatenate([labels[0], labels[:, 0]]),
                    np.concatenate([labels[-1], labels[:, -1]])):
        if a and b:
            ra, rb = a, b
            while parent[ra] != ra:
                ra = parent[ra]
            while parent[rb] != rb:
                rb = parent[rb]
            parent[max(ra, rb)] = min(ra, rb)
    return len({int(_root(parent, i)) for i in range(1, n + 1)})


def _root(parent: np.ndarray, i: int) -> int:
    while parent[i] != i:
        i = parent[i]
    return i


def main() -> int:
    run_sweeping(L=L, n_tracers=NT, w=W, n_sweeps=10)  # JIT cache
    start = time.perf_counter()
    result = run_sweeping(L=L, n_tracers=NT, w=W, n_sweeps=SWEEPS, seed=1)
    ours = SWEEPS / (time.perf_counter() - start)
    start = time.perf_counter()
    numpy_sweeping(BASELINE_SWEEPS)
    theirs = BASELINE_SWEEPS / (time.perf_counter() - start)
    print(f"filament-lab run_sweeping:  {ours:9.0f} sweeps/s (final ⟨s⟩ = "
          f"{result.mean_cluster_size[-1]:.1f})")
    print(f"plain numpy + ndimage loop: {theirs:9.0f} sweeps/s")
    print(f"ratio: {ours / theirs:.0f}x (target >= 40 000 sweeps/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
