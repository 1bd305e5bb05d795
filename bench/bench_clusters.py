"""Clustering 600 tracers: filament-lab's Numba cell list against cKDTree + connected_components.

Both find the same partition (tests/analysis/test_clusters.py); timed on the same frames in the
same run, on uniform frames (the start of a run) and on the plateau's clustered ones. Target: at
least 5× faster.
"""

from __future__ import annotations

import sys

import numpy as np
from common import best_time
from filament_lab_analysis.clusters import Clusters
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

N_TRACERS, N_FRAMES, D = 600, 200, 0.5


def scipy_clusters(xy: np.ndarray, diameter: float) -> int:
    pairs = cKDTree(xy).query_pairs(1.2 * diameter, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(xy),) * 2)
    return connected_components(graph, directed=False)[0]


def _plateau() -> tuple[np.ndarray, float]:
    """The tracers of the paper preset's state at 20 000 τ̃ (the committed test checkpoint):
    compact clusters against the wall. Returns positions (σ) and the tracer diameter (σ)."""
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "tests/sim_node/data/steady_paper_20000.npz"
    with np.load(path, allow_pickle=False) as data:
        params = json.loads(str(data["params"]))
        pos = data["pos"]
    return pos[-params["n_tracers"]:], float(params["tracer_diameter"])


def _time(label: str, frames: list[np.ndarray], diameter: float) -> float:
    clusters = Clusters(diameter)
    assert all(clusters.compute(f).n_clusters == scipy_clusters(f, diameter)
               for f in frames[:20])
    ours = best_time(lambda: [clusters.compute(f) for f in frames])
    theirs = best_time(lambda: [scipy_clusters(f, diameter) for f in frames])
    print(f"{label}: filament-lab {len(frames) / ours:7.0f} frames/s, cKDTree + "
          f"connected_components {len(frames) / theirs:7.0f} frames/s, ratio "
          f"{theirs / ours:.1f}x (target >= 5x)")
    return theirs / ours


def main() -> int:
    rng = np.random.default_rng(0)
    # The paper's arena: D = 50 σ, 600 tracers of 0.5 σ, spread uniformly (the start) ...
    uniform = [np.sqrt(rng.uniform(0, 24**2, N_TRACERS))[:, None]
               * np.exp(1j * rng.uniform(0, 2 * np.pi, N_TRACERS))[:, None]
               for _ in range(N_FRAMES)]
    _time("uniform (the start)", [np.column_stack([z.real.ravel(), z.imag.ravel()])
                                  for z in uniform], D)
    # ... and collected: the plateau's clusters, jittered by a hundredth of a diameter per frame.
    tracers, diameter = _plateau()
    _time(f"clustered (the plateau, {len(tracers)} tracers)",
          [tracers + rng.normal(0, 0.01 * diameter, tracers.shape) for _ in range(N_FRAMES)],
          diameter)
    return 0


if __name__ == "__main__":
    sys.exit(main())
