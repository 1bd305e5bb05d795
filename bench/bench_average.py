"""⟨s⟩ read as a number average or as a weight average: does the reading move s_L and τ/t*?

The design pins ⟨s⟩ = Σ s P(s) = N_t / (number of clusters), the number average. A paper
may instead mean the weight average Σ s² n_s / N_t, the size of the cluster a random
particle is in. For each bag given (default: the finished runs of the committed Fig. 3
sweep, ``sweeps/fig3/*/bag``, which `filament-lab sweep sweeps/fig3.yaml` regenerates), both
series are fitted with the same saturating exponential (filament_lab_analysis.growth.fit_growth);
t* is the
summary's. Prints one row per run: s_L, τ/t* and whether the fit saturated, for each reading.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from filament_lab_analysis.clusters import DEFAULT_LINK_FACTOR, Clusters
from filament_lab_analysis.growth import fit_growth
from filament_lab_analysis.spatial import CentreOfMassSpeed
from filament_lab_bags.reader import BagFrames

ROOT = Path(__file__).resolve().parents[1]


def averages(bag: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, float | None]:
    """Times (s), number and weight averages of the cluster size per frame, and t* (s)."""
    reader = BagFrames(bag)
    t, number, weight = [], [], []
    clusters = None
    speed = CentreOfMassSpeed()
    start = None
    for frame in reader:
        if clusters is None:
            assert reader.arena is not None
            clusters = Clusters(reader.arena.tracer_diameter_m, link_factor=DEFAULT_LINK_FACTOR)
        start = frame.stamp_ns if start is None else start
        now = (frame.stamp_ns - start) * 1e-9
        sizes = clusters.compute(frame.tracers).sizes
        t.append(now)
        number.append(sizes.sum() / len(sizes))
        weight.append((sizes.astype(np.float64) ** 2).sum() / sizes.sum())
        speed.push(now, frame.beads)
    assert reader.arena is not None
    return (np.array(t), np.array(number), np.array(weight),
            speed.t_star_s(reader.arena.arena_diameter_m))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bags", type=Path, nargs="*", help="bags (default: the Fig. 3 runs)")
    args = parser.parse_args()
    bags = args.bags or sorted(p.parent / "bag" for p in
                               (ROOT / "sweeps" / "fig3").glob("*/result.json")
                               if (p.parent / "bag").is_dir())
    if not bags:
        print("no bags: run `filament-lab sweep sweeps/fig3.yaml` first, or name bags",
              file=sys.stderr)
        return 1
    print("| run | t* (τ̃) | number average: s_L, τ/t* | weight average: s_L, τ/t* |")
    print("|---|---|---|---|")
    for bag in bags:
        t, number, weight, t_star = averages(bag)
        cells = []
        for series in (number, weight):
            fit = fit_growth(t, series)
            if fit is None:
                cells.append("no fit")
                continue
            mark = "" if fit.saturated else " (not saturated)"
            ratio = f"{fit.tau_s / t_star:.0f}" if t_star else "—"
            cells.append(f"{fit.s_L:.2f}, {ratio}{mark}")
        name = bag.parent.name if bag.name == "bag" else bag.name
        print(f"| {name} | {t_star:.0f} | {cells[0]} | {cells[1]} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
