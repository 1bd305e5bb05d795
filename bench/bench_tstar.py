"""t* = D / v̄ read at frame intervals from 0.1 to 10 τ̃ from one trajectory: the ballistic
speed of the centre of mass (what `reprocess` uses) against the path per frame (the old one).

The table of docs/analysis.md: for each filament (N = 37 at κ = 1 and 10, N = 9 at κ = 0.1;
N_t = 600, D = 50 σ, seed 0), 1 500 τ̃ with the centre of mass taken every 0.1 τ̃, then thinned to
each interval. About four to five minutes on one core (4 min 18 s in an outside read).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from filament_lab_analysis.spatial import CentreOfMassSpeed
from filament_lab_sim.presets import preset
from filament_lab_sim.run import Simulation

FINE = 0.1  # τ̃
INTERVALS = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)  # τ̃
FILAMENTS = ((37, 1.0), (37, 10.0), (9, 0.1))


def centre_track(n_beads: int, kappa: float, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Times (τ̃) and centre-of-mass positions (σ) every FINE τ̃ of one run."""
    params = preset("paper").with_updates({"n_beads": n_beads, "kappa": kappa, "seed": 0})
    sim = Simulation(params)
    steps = int(round(FINE / params.dt))
    count = int(round(duration / FINE)) + 1
    t, xy = np.arange(count) * FINE, np.empty((count, 2))
    for k in range(count):
        xy[k] = sim.beads.mean(axis=0)
        sim.run(steps)
    return t, xy


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=1500.0, help="τ̃ per run (1 500)")
    args = parser.parse_args()
    diameter = preset("paper").arena_diameter
    head = " | ".join(f"{dt:g}" for dt in INTERVALS)
    print(f"| filament | t* from | {head} |")
    print("|---|---|" + "---|" * len(INTERVALS))
    for n_beads, kappa in FILAMENTS:
        t, xy = centre_track(n_beads, kappa, args.duration)
        ballistic, path = [], []
        for dt in INTERVALS:
            every = int(round(dt / FINE))
            speed = CentreOfMassSpeed()
            for k in range(0, len(t), every):
                speed.push(float(t[k]), xy[k][None, :])
            flag = "" if speed.resolved else " ⚠"
            ballistic.append(f"{diameter / speed.speed_m_s:.0f}{flag}")
            path.append(f"{diameter / speed.path_speed_m_s:.0f}")
        name = f"N = {n_beads}, κ = {kappa:g}"
        print(f"| {name} | path per frame (τ̃) | " + " | ".join(path) + " |")
        print(f"| {name} | ballistic speed (τ̃) | " + " | ".join(ballistic) + " |")
    print("⚠: the frames do not resolve the ballistic regime (t_star_resolved false)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
