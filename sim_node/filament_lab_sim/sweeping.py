"""The paper's sweeping model (Methods and SI section 5) on a periodic L × L grid.

Each sweep picks an orientation (vertical or horizontal, equal odds) and a position x. With w the
half-width of the SI rule, a tracer at x−w < x_t < x moves to x−w−1 and one at x ≤ x_t < x+w to
x+w+1; a tracer whose target is occupied slides on in the same direction to the next free site.
Sliding never re-enters the band [x−w, x+w]: when no free site is left outside it the run halts
(the SI's "no empty spot"). The swept band is W = 2w + 1 cells wide. After every sweep clusters
are counted with 4-connectivity on the torus. Everything runs in one Numba call.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
from filament_lab_bags.errors import FilamentLabError


class SweepHalted(FilamentLabError):
    """No free site was left along a sweep direction."""


@numba.njit(cache=True)
def _root(parent: np.ndarray, i: int) -> int:
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@numba.njit(cache=True)
def _count_clusters(grid: np.ndarray, px: np.ndarray, py: np.ndarray, parent: np.ndarray) -> int:
    n = px.shape[0]
    size = grid.shape[0]
    for i in range(n):
        parent[i] = i
    clusters = n
    for i in range(n):
        for dx, dy in ((1, 0), (0, 1)):
            j = grid[(px[i] + dx) % size, (py[i] + dy) % size]
            if j >= 0:
                ri, rj = _root(parent, i), _root(parent, j)
                if ri != rj:
                    parent[max(ri, rj)] = min(ri, rj)
                    clusters -= 1
    return clusters


@numba.njit(cache=True)
def _slide(grid: np.ndarray, px: np.ndarray, py: np.ndarray, movers: np.ndarray, n_movers: int,
           line: int, start: int, step: int, span: int, vertical: bool) -> bool:
    """Place lifted tracers from ``start`` onwards by ``step``, skipping occupied sites."""
    size = grid.shape[0]
    offset = 0
    for k in range(n_movers):
        while offset < span:
            c = (start + step * offset) % size
            cell = grid[c, line] if vertical else grid[line, c]
            if cell < 0:
                break
            offset += 1
        if offset >= span:
            return False
        c = (start + step * offset) % size
        i = movers[k]
        if vertical:
            grid[c, line] = i
            px[i], py[i] = c, line
        else:
            grid[line, c] = i
            px[i], py[i] = line, c
        offset += 1
    return True


@numba.njit(cache=True)
def _sweep_once(grid: np.ndarray, px: np.ndarray, py: np.ndarray, vertical: bool, x: int, w: int,
                left: np.ndarray, right: np.ndarray) -> int:
    """Apply one sweep in place; returns −1, or the line on which no free site was left."""
    size = grid.shape[0]
    span = size - (2 * w + 1)
    for line in range(size):
        n_left, n_right = 0, 0
        for d in range(-(w - 1), w):
            c = (x + d) % size
            i = grid[c, line] if vertical else grid[line, c]
            if i >= 0:
                if d < 0:
                    left[n_left] = i
                    n_left += 1
                else:
                    right[n_right] = i
                    n_right += 1
                if vertical:
                    grid[c, line] = -1
                else:
                    grid[line, c] = -1
        if n_left and not _slide(grid, px, py, left, n_left, line, x - w - 1, -1, span, vertical):
            return line
        if n_right and not _slide(grid, px, py, right, n_right, line, x + w + 1, 1, span,
                                  vertical):
            return line
    return -1


@numba.njit(cache=True)
def _run(size: int, n_tracers: int, w: int, n_sweeps: int, seed: int, record_every: int,
         records: np.ndarray, bands: np.ndarray, n_clusters: np.ndarray) -> tuple[int, int]:
    """Run the model; returns (sweeps done, halting line or −1)."""
    np.random.seed(seed)
    grid = -np.ones((size, size), dtype=np.int32)
    sites = np.random.permutation(size * size)[:n_tracers]
    px = np.empty(n_tracers, dtype=np.int64)
    py = np.empty(n_tracers, dtype=np.int64)
    for i in range(n_tracers):
        px[i], py[i] = sites[i] // size, sites[i] % size
        grid[px[i], py[i]] = i
    parent = np.empty(n_tracers, dtype=np.int64)
    left = np.empty(w, dtype=np.int64)
    right = np.empty(w, dtype=np.int64)
    n_clusters[0] = _count_clusters(grid, px, py, parent)
    n_rec = 0
    if record_every > 0:
        records[0, :, 0], records[0, :, 1] = px, py
        n_rec = 1
    for sweep in range(n_sweeps):
        vertical = np.random.randint(0, 2) == 0
        x = np.random.randint(0, size)
        bands[sweep, 0], bands[sweep, 1] = 0 if vertical else 1, x
        line = _sweep_once(grid, px, py, vertical, x, w, left, right)
        if line >= 0:
            return sweep, line
        n_clusters[sweep + 1] = _count_clusters(grid, px, py, parent)
        if record_every > 0 and (sweep + 1) % record_every == 0:
            records[n_rec, :, 0], records[n_rec, :, 1] = px, py
            n_rec += 1
    return n_sweeps, -1


#: Limits that keep a mistyped number from asking for gigabytes: the grid (int32, L²), the
#: per-sweep arrays (24 bytes a sweep) and the recorded states (16 bytes a tracer a state).
MAX_L = 4096
MAX_SWEEPS = 10_000_000
MAX_RECORDED_CELLS = 25_000_000


@dataclass(frozen=True)
class SweepResult:
    """Outcome of a sweeping-model run.

    Attributes:
        n_clusters: Clusters after each sweep, shape (n_sweeps + 1,); index 0 before the first.
        mean_cluster_size: ⟨s⟩ = N_t / n_clusters, shape (n_sweeps + 1,).
        bands: (orientation, position) of each sweep, shape (n_sweeps, 2); 0 = vertical band
            (tracers pushed along x), 1 = horizontal.
        positions: Grid cells (x, y) of every tracer at each recorded sweep, shape
            (n_records, N_t, 2), or shape (0, N_t, 2) when nothing was recorded.
        record_every: Sweeps between recorded states (0: none).
        halted_at: Sweep at which no free site was left, or None.
    """

    n_clusters: np.ndarray
    mean_cluster_size: np.ndarray
    bands: np.ndarray
    positions: np.ndarray
    record_every: int
    halted_at: int | None


def run_sweeping(*, L: int, n_tracers: int, w: int, n_sweeps: int, seed: int = 0,
                 record_every: int = 0) -> SweepResult:
    """Run the sweeping model.

    Args:
        L: Grid side (cells).
        n_tracers: N_t tracers, one per cell (at most L², at least 1).
        w: Half-width of the SI rule (cells); the band is 2w + 1 cells, so 1 ≤ w and 2w + 1 < L.
        n_sweeps: Number of sweeps.
        seed: Random seed (the same seed gives the same run).
        record_every: Keep tracer positions every this many sweeps (0: never).

    Raises:
        ValueError: Parameters out of range.
    """
    if L < 3 or w < 1 or 2 * w + 1 >= L:
        raise ValueError(f"need L >= 3 and 1 <= w with 2w + 1 < L, got L={L}, w={w}")
    if L > MAX_L:
        raise ValueError(f"L must be at most {MAX_L} cells, got {L}")
    if not 1 <= n_tracers <= L * L:
        raise ValueError(f"n_tracers must be in 1..L² = {L * L}, got {n_tracers}")
    for name, value in (("n_sweeps", n_sweeps), ("record_every", record_every)):
        if value < 0:
            raise ValueError(f"{name} must be non-negative, got {value}")
    if n_sweeps > MAX_SWEEPS:
        raise ValueError(f"n_sweeps must be at most {MAX_SWEEPS:,}, got {n_sweeps:,}")
    n_records = n_sweeps // record_every + 1 if record_every else 0
    if n_records * n_tracers > MAX_RECORDED_CELLS:
        raise ValueError(f"recording {n_records:,} states of {n_tracers} tracers would hold "
                         f"{n_records * n_tracers:,} cells (at most {MAX_RECORDED_CELLS:,}); "
                         "record less often")
    records = np.zeros((max(n_records, 1), n_tracers, 2), dtype=np.int64)
    bands = np.zeros((n_sweeps, 2), dtype=np.int64)
    n_clusters = np.zeros(n_sweeps + 1, dtype=np.int64)
    done, _ = _run(L, n_tracers, w, n_sweeps, seed, record_every, records, bands, n_clusters)
    kept = done // record_every + 1 if record_every else 0
    counts = n_clusters[: done + 1]
    return SweepResult(
        n_clusters=counts,
        mean_cluster_size=n_tracers / counts,
        bands=bands[:done],
        positions=records[:kept],
        record_every=record_every,
        halted_at=done if done < n_sweeps else None,
    )


def sweep_once(cells: np.ndarray, *, L: int, w: int, vertical: bool, x: int) -> np.ndarray:
    """Apply one sweep to tracer cells, shape (N_t, 2) as (x, y); returns the new cells.

    Raises:
        SweepHalted: No free site was left along the sweep direction.
    """
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    grid = -np.ones((L, L), dtype=np.int32)
    grid[cells[:, 0], cells[:, 1]] = np.arange(len(cells))
    px, py = cells[:, 0].copy(), cells[:, 1].copy()
    line = _sweep_once(grid, px, py, vertical, x % L, w, np.empty(w, np.int64),
                       np.empty(w, np.int64))
    if line >= 0:
        raise SweepHalted(f"no free site left along the sweep on line {line}")
    return np.column_stack([px, py])


def count_clusters(cells: np.ndarray, *, L: int) -> int:
    """Number of 4-connected clusters of occupied cells on the periodic L × L grid."""
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    grid = -np.ones((L, L), dtype=np.int32)
    grid[cells[:, 0], cells[:, 1]] = np.arange(len(cells))
    return int(_count_clusters(grid, cells[:, 0].copy(), cells[:, 1].copy(),
                               np.empty(len(cells), np.int64)))
