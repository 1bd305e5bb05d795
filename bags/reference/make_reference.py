#!/usr/bin/env python3
"""Regenerate the reference recordings in this folder: small bags whose answers are known.

Run ``.venv/bin/python bags/reference/make_reference.py`` (``--force`` to replace them). Each
bag is built from closed-form motion, not from the analysis code, and ``KNOWN`` holds what
``filament-lab reprocess`` must find in it (tests/analysis/test_reference_bags.py checks them).

- ``glide/``: a straight 10-bead rod gliding along +x at 0.05 m/s past five fixed clusters of
  sizes 1, 1, 2, 3, 4. t* = D / v, W = the rod's width, ℓ_p undefined (a rigid rod), ⟨s⟩ = 2.2.
- ``growth.mcap`` (a bare MCAP file): 60 tracers grouped into clusters whose mean size follows
  1 + s_L (1 − e^(−k t)); the chain is a fresh worm-like conformation of known ℓ_p every frame,
  its centre of mass moving on a circle at constant speed, fast enough that the relaxation
  1/k (5 s) is longer than one passage t* = D/v (4 s): a faster one is a start-up transient, not
  a plateau (docs/analysis.md, the saturation criteria).
- ``alone/``: a filament alone (zero tracers), a rod circling the arena centre.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from pathlib import Path

import numpy as np
from filament_lab_bags.contract import Arena
from filament_lab_bags.writer import BagWriter

HERE = Path(__file__).resolve().parent
FPS = 10.0

GLIDE = dict(n_beads=10, bead_m=0.01, speed_m_s=0.05, arena_m=1.0, tracer_m=0.02, frames=160,
             cluster_sizes=(1, 1, 2, 3, 4))
GROWTH = dict(n_tracers=60, s_L=5.0, k_per_s=0.2, n_beads=20, bead_m=0.01, lp_m=0.05,
              arena_m=0.6, tracer_m=0.01, frames=240, orbit_m=0.15, omega_rad_s=1.0, seed=7)
ALONE = dict(n_beads=8, bead_m=0.02, arena_m=0.8, orbit_m=0.2, omega_rad_s=1.0, frames=120)


def _orbit_speed(orbit_m: float, omega: float) -> float:
    """Centre-of-mass speed on a circle, ωr (the ballistic fit of filament_lab_analysis.spatial
    reads it
    to (7/24)(ω/FPS)² relative: 0.3 % for growth.mcap and alone)."""
    return orbit_m * omega


KNOWN = {
    "glide": {
        "n_clusters": len(GLIDE["cluster_sizes"]),
        "mean_cluster_size": sum(GLIDE["cluster_sizes"]) / len(GLIDE["cluster_sizes"]),
        "t_star": GLIDE["arena_m"] / GLIDE["speed_m_s"],
        "W_m": GLIDE["bead_m"],
        "lc_m": (GLIDE["n_beads"] - 1) * GLIDE["bead_m"],
    },
    "growth.mcap": {
        "s_L": GROWTH["s_L"],
        "k_eff": GROWTH["k_per_s"],
        "lp_m": GROWTH["lp_m"],
        "t_star": GROWTH["arena_m"] / _orbit_speed(GROWTH["orbit_m"], GROWTH["omega_rad_s"]),
        "s_norm_L": GROWTH["s_L"] / GROWTH["n_tracers"],
    },
    "alone": {
        "t_star": ALONE["arena_m"] / _orbit_speed(ALONE["orbit_m"], ALONE["omega_rad_s"]),
        "n_tracers": 0,
        # A straight rod tangent to its circular orbit sweeps an annulus from R − d/2 out to its
        # end caps at √(R² + (ℓ_c/2)²) + d/2.
        "W_m": float(np.hypot(ALONE["orbit_m"], (ALONE["n_beads"] - 1) * ALONE["bead_m"] / 2)
                     - ALONE["orbit_m"] + ALONE["bead_m"]),
    },
}


def _rod(n: int, b: float, centre: np.ndarray, heading: float) -> np.ndarray:
    """Beads of a straight rod, head first (the head leads along ``heading``)."""
    offsets = (np.arange(n)[::-1] - (n - 1) / 2) * b
    return centre + offsets[:, None] * np.array([np.cos(heading), np.sin(heading)])


def _cluster_rows(sizes: list[int], spacing: float, origin: np.ndarray, gap: float) -> np.ndarray:
    """Clusters as rows of touching tracers, ``gap`` apart, rows stacked upwards."""
    points, y, x = [], origin[1], origin[0]
    for size in sizes:
        if x + size * spacing > -origin[0]:
            x, y = origin[0], y + gap
        points += [(x + i * spacing, y) for i in range(size)]
        x += size * spacing + gap
    return np.array(points, dtype=np.float64).reshape(-1, 2)


def write_glide(path: Path, *, force: bool) -> None:
    g = GLIDE
    lc = (g["n_beads"] - 1) * g["bead_m"]
    arena = Arena(system="sim", arena_diameter_m=g["arena_m"], tracer_diameter_m=g["tracer_m"],
                  n_tracers=sum(g["cluster_sizes"]), bead_diameter_m=g["bead_m"],
                  n_beads=g["n_beads"], contour_length_m=lc,
                  extra={"reference": "glide", "source": "bags/reference/make_reference.py"})
    tracers = _cluster_rows(list(g["cluster_sizes"]), g["tracer_m"], np.array([-0.3, 0.2]), 0.05)
    with BagWriter(path, arena=arena, force=force, flush_every_s=math.inf) as bag:
        for k in range(g["frames"]):
            t = k / FPS
            beads = _rod(g["n_beads"], g["bead_m"], np.array([-0.4 + g["speed_m_s"] * t, 0.0]), 0.0)
            bag.write_frame(round(t * 1e9), tracers_m=tracers, beads_m=beads)


def _equal_clusters(n_tracers: int, mean_size: float) -> list[int]:
    n_clusters = max(1, min(n_tracers, round(n_tracers / mean_size)))
    base, extra = divmod(n_tracers, n_clusters)
    return [base + 1] * extra + [base] * (n_clusters - extra)


def _worm_like(rng: np.random.Generator, n: int, b: float, lp: float) -> np.ndarray:
    """A 2D chain with Gaussian turning angles of variance 2b/ℓ_p: ⟨t̂_i·t̂_{i+k}⟩ = e^(−kb/ℓ_p)."""
    turns = rng.normal(0.0, np.sqrt(2 * b / lp), n - 2)
    angles = rng.uniform(0, 2 * np.pi) + np.concatenate([[0.0], np.cumsum(turns)])
    steps = b * np.column_stack([np.cos(angles), np.sin(angles)])
    beads = np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])
    return beads - beads.mean(axis=0)


def write_growth(path: Path, *, force: bool) -> None:
    g = GROWTH
    rng = np.random.default_rng(g["seed"])
    lc = (g["n_beads"] - 1) * g["bead_m"]
    arena = Arena(system="sim", arena_diameter_m=g["arena_m"], tracer_diameter_m=g["tracer_m"],
                  n_tracers=g["n_tracers"], bead_diameter_m=g["bead_m"], n_beads=g["n_beads"],
                  contour_length_m=lc,
                  extra={"reference": "growth", "source": "bags/reference/make_reference.py"})
    staging = path.with_suffix(".dir")
    shutil.rmtree(staging, ignore_errors=True)
    with BagWriter(staging, arena=arena, force=True, flush_every_s=math.inf) as bag:
        for k in range(g["frames"]):
            t = k / FPS
            target = 1 + g["s_L"] * (1 - np.exp(-g["k_per_s"] * t))
            sizes = _equal_clusters(g["n_tracers"], target)
            tracers = _cluster_rows(sizes, g["tracer_m"], np.array([-0.2, -0.25]),
                                    3 * g["tracer_m"])
            phase = g["omega_rad_s"] * t
            com = g["orbit_m"] * np.array([np.cos(phase), np.sin(phase)])
            beads = _worm_like(rng, g["n_beads"], g["bead_m"], g["lp_m"]) + com
            bag.write_frame(round(t * 1e9), tracers_m=tracers, beads_m=beads)
    if path.exists():
        if not force:
            raise SystemExit(f"{path} exists; pass --force")
        path.unlink()
    (staging / f"{staging.name}.mcap").rename(path)
    shutil.rmtree(staging)


def write_alone(path: Path, *, force: bool) -> None:
    a = ALONE
    lc = (a["n_beads"] - 1) * a["bead_m"]
    arena = Arena(system="robot", arena_diameter_m=a["arena_m"], tracer_diameter_m=0.02,
                  n_tracers=0, bead_diameter_m=a["bead_m"], n_beads=a["n_beads"],
                  contour_length_m=lc,
                  extra={"reference": "alone", "source": "bags/reference/make_reference.py"})
    with BagWriter(path, arena=arena, force=force, flush_every_s=math.inf) as bag:
        for k in range(a["frames"]):
            t = k / FPS
            phase = a["omega_rad_s"] * t
            com = a["orbit_m"] * np.array([np.cos(phase), np.sin(phase)])
            beads = _rod(a["n_beads"], a["bead_m"], com, phase + np.pi / 2)
            bag.write_frame(round(t * 1e9), tracers_m=np.zeros((0, 2)), beads_m=beads)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("--out", type=Path, default=HERE, help="folder (default: this one)")
    parser.add_argument("--force", action="store_true", help="replace existing recordings")
    args = parser.parse_args(argv)
    for name, write in (("glide", write_glide), ("growth.mcap", write_growth),
                        ("alone", write_alone)):
        path = args.out / name
        if path.exists() and not args.force:
            print(f"{path} exists; pass --force to regenerate", file=sys.stderr)
            return 2
        write(path, force=args.force)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
