"""Clustering 600 tracers: filament-lab's Numba cell list against cKDTree + connected_components.

Both find the same partition (tests/analysis/test_clusters.py); timed on the same frames in the
same run. Target: at least 5× faster.
"""

from __future__ import annotations

import sys

import numpy as np
from analysis.clusters import Clusters
from common import best_time
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

N_TRACERS, N_FRAMES, D = 600, 200, 0.5


def scipy_clusters(xy: np.ndarray) -> int:
    pairs = cKDTree(xy).query_pairs(1.2 * D, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(xy),) * 2)
    return connected_components(graph, directed=False)[0]


def main() -> int:
    rng = np.random.default_rng(0)
    # The paper's arena: D = 50 σ, 600 tracers of 0.5 σ, uniform and clustered states.
    uniform = [np.sqrt(rng.uniform(0, 24**2, N_TRACERS))[:, None]
               * np.exp(1j * rng.uniform(0, 2 * np.pi, N_TRACERS))[:, None]
               for _ in range(N_FRAMES)]
    frames = [np.column_stack([z.real.ravel(), z.imag.ravel()]) for z in uniform]
    clusters = Clusters(D)
    assert all(clusters.compute(f).n_clusters == scipy_clusters(f) for f in frames[:20])
    ours = best_time(lambda: [clusters.compute(f) for f in frames])
    theirs = best_time(lambda: [scipy_clusters(f) for f in frames])
    print(f"filament-lab Clusters:           {N_FRAMES / ours:9.0f} frames/s")
    print(f"cKDTree + connected_components:  {N_FRAMES / theirs:9.0f} frames/s")
    print(f"ratio: {theirs / ours:.1f}x (target >= 5x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
