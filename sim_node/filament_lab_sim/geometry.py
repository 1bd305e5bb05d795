"""Arena geometry and the initial state: wall beads, re-injectors, filament and tracers (σ units).

The wall is a ring of stationary beads of diameter 1 at radius D/2, spaced 0.5 σ apart so that
no tracer (0.5 σ) can squeeze between two of them (it would have to come within 0.25 σ of a
wall bead's centre, far inside the WCA core). Each re-injector is a triangle of three stationary
beads, base on the wall and apex pointing inwards, spread evenly around the ring.
"""

from __future__ import annotations

import numpy as np

from .topology import Topology

WALL_SPACING = 0.5
WALL_SIGMA = 1.0
#: Largest area fraction of tracer exclusion discs (diameter 2^(1/6) d) placed at random:
#: random sequential adsorption of discs jams near 0.547.
MAX_PACKING = 0.45


def wall_beads(arena_diameter: float) -> np.ndarray:
    """Centres of the ring of wall beads, shape (n, 2), σ."""
    radius = arena_diameter / 2
    n = int(np.ceil(2 * np.pi * radius / WALL_SPACING))
    phi = 2 * np.pi * np.arange(n) / n
    return radius * np.column_stack([np.cos(phi), np.sin(phi)])


def reinjectors(arena_diameter: float, count: int, *, phase: float = 0.0) -> np.ndarray:
    """Centres of ``count`` three-bead triangles (base on the wall, apex inwards), shape
    (3·count, 2)."""
    if count == 0:
        return np.zeros((0, 2))
    radius = arena_diameter / 2 - 0.5
    beads = []
    for phi in phase + 2 * np.pi * np.arange(count) / count:
        radial = np.array([np.cos(phi), np.sin(phi)])
        tangent = np.array([-np.sin(phi), np.cos(phi)])
        beads += [radius * radial + 0.5 * tangent, radius * radial - 0.5 * tangent,
                  (radius - np.sqrt(3) / 2) * radial]
    return np.array(beads)


def layout(topology: Topology) -> np.ndarray:
    """Bead coordinates with unit bonds and no overlaps, centred on the origin, shape (N, 2).

    Each connected component is laid out from its first bead by a walk along the bonds: a
    chain runs straight along +x, a second branch from a bead leaves at ±60°, …; components are
    placed side by side on a square grid.
    """
    n = topology.n_beads
    neighbours: list[list[int]] = [[] for _ in range(n)]
    for i, j in topology.bonds:
        neighbours[int(i)].append(int(j))
        neighbours[int(j)].append(int(i))
    pos = np.full((n, 2), np.nan)
    heading = np.zeros(n)
    components: list[list[int]] = []
    for root in range(n):
        if not np.isnan(pos[root, 0]):
            continue
        pos[root] = 0.0
        members, stack = [root], [root]
        while stack:
            i = stack.pop()
            turns = 0
            for j in neighbours[i]:
                if np.isnan(pos[j, 0]):
                    angle = heading[i] + (np.pi / 3) * ((turns + 1) // 2) * (-1) ** turns
                    heading[j] = angle
                    pos[j] = pos[i] + [np.cos(angle), np.sin(angle)]
                    turns += 1
                    members.append(j)
                    stack.append(j)
        components.append(members)
    if len(components) > 1:
        spacing = max(np.ptp(pos[c], axis=0).max() for c in components) + 2.0
        side = int(np.ceil(np.sqrt(len(components))))
        for k, members in enumerate(components):
            offset = spacing * np.array([k % side, k // side], dtype=np.float64)
            pos[members] += offset - pos[members].mean(axis=0)
    return pos - pos.mean(axis=0)


def place_tracers(rng: np.random.Generator, count: int, *, radius: float, sigma: float,
                  obstacles: np.ndarray, obstacle_sigma: np.ndarray) -> np.ndarray:
    """``count`` tracer centres uniform in the disc of ``radius``, out of WCA range of everything.

    Raises:
        ValueError: The disc is too crowded to place them.
    """
    cut = 2 ** (1 / 6)
    fraction = count * (cut * sigma / 2) ** 2 / radius**2
    if fraction > MAX_PACKING:
        raise ValueError(f"could not place {count} tracers: they would cover {fraction:.0%} of "
                         f"the arena (at most {MAX_PACKING:.0%}); use fewer tracers or a larger "
                         "arena")
    placed = np.zeros((count, 2))
    attempts = 0
    k = 0
    while k < count:
        attempts += 1
        if attempts > 200 * count + 10_000:
            raise ValueError(f"could not place {count} tracers without overlap; "
                             "use fewer tracers or a larger arena")
        batch = rng.uniform(-radius, radius, (256, 2))
        batch = batch[np.hypot(batch[:, 0], batch[:, 1]) < radius]
        for p in batch:
            if len(obstacles):
                d = np.hypot(*(obstacles - p).T)
                if np.any(d < cut * 0.5 * (sigma + obstacle_sigma)):
                    continue
            if k and np.any(np.hypot(*(placed[:k] - p).T) < cut * sigma):
                continue
            placed[k] = p
            k += 1
            if k == count:
                break
    return placed
