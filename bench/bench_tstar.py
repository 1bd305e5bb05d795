"""t* = D / v̄ at the paper preset for κ = 1, 10 and 100, read at two frame intervals.

The figures of docs/engine.md's two t* tables: one trajectory per κ (N = 37, N_t = 600,
D = 50 σ, seed 0), the centre of mass sampled every 1 τ̃ and every 10 τ̃ of the same run, and
v̄ and t* from analysis.spatial.CentreOfMassSpeed (what `reprocess` uses) over the first 200 and
400 τ̃. Also ℓ_p/ℓ_c from the 1 τ̃ frames. About a minute on one core.
"""

from __future__ import annotations

import sys

from analysis.conformation import TangentCorrelation
from analysis.spatial import CentreOfMassSpeed
from sim_node.presets import preset
from sim_node.run import Simulation

SPANS = (200, 400)  # τ̃
EVERY = (1, 10)  # τ̃


def main() -> int:
    print("κ | span | v̄ (1 τ̃ frames) | t* | v̄ (10 τ̃ frames) | t* | ℓ_p/ℓ_c")
    for kappa in (1.0, 10.0, 100.0):
        params = preset("paper").with_updates({"kappa": kappa, "seed": 0})
        sim = Simulation(params)
        steps = int(round(1.0 / params.dt))
        speeds = {(span, every): CentreOfMassSpeed() for span in SPANS for every in EVERY}
        tangents = TangentCorrelation(params.n_beads)
        for k in range(max(SPANS) + 1):
            beads = sim.beads
            for (span, every), speed in speeds.items():
                if k <= span and k % every == 0:
                    speed.push(float(k), beads)
            if k <= SPANS[0]:
                tangents.push(beads)
            sim.run(steps)
        lc = sim.filament.contour_length
        lp = tangents.lp_m
        for span in SPANS:
            row = [f"{kappa:g}", f"{span}"]
            for every in EVERY:
                v = speeds[span, every].speed_m_s
                row += [f"{v:.3f} σ/τ̃", f"{params.arena_diameter / v:.0f} τ̃"]
            row.append("—" if lp is None else f"{lp / lc:.2f}")
            print(" | ".join(row))
    return 0


if __name__ == "__main__":
    sys.exit(main())
