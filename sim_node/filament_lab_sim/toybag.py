"""Recording sweeping-model states as a contract bag, so ``reprocess`` treats them like any run.

One cell is ``cell_m`` metres and one sweep ``sweep_s`` seconds; the box is centred on the arena
origin. /tracers holds the occupied cells; /chain holds the midline of the band swept just
before the frame (L points, width 2w + 1 cells), the model's stand-in for the filament. The
analysis is not periodic, so a cluster that wraps around the box counts as two there.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from filament_lab_bags.contract import Arena
from filament_lab_bags.writer import BagWriter

from .sweeping import SweepResult


def toy_arena(*, L: int, n_tracers: int, w: int, seed: int, cell_m: float, sweep_s: float,
              record_every: int) -> Arena:
    """The /arena description of a sweeping-model run."""
    return Arena(
        system="toy",
        arena_diameter_m=L * cell_m,
        tracer_diameter_m=cell_m,
        n_tracers=n_tracers,
        bead_diameter_m=(2 * w + 1) * cell_m,
        n_beads=L,
        contour_length_m=(L - 1) * cell_m,
        extra={"model": "sweeping", "L": L, "w": w, "W_cells": 2 * w + 1, "seed": seed,
               "cell_m": cell_m, "sweep_s": sweep_s, "record_every": record_every,
               "periodic": True},
    )


def band_midline(orientation: int, position: int, L: int) -> np.ndarray:
    """Cell coordinates (x, y) of a band's midline, shape (L, 2); 0 = vertical band at x."""
    along = np.arange(L)
    across = np.full(L, position)
    return np.column_stack([across, along] if orientation == 0 else [along, across])


def write_toy_bag(path: Path, result: SweepResult, *, L: int, w: int, seed: int, cell_m: float,
                  sweep_s: float, force: bool = False) -> None:
    """Write the recorded states of ``result`` (``record_every`` > 0) as a bag directory."""
    arena = toy_arena(L=L, n_tracers=result.positions.shape[1], w=w, seed=seed, cell_m=cell_m,
                      sweep_s=sweep_s, record_every=result.record_every)
    centre = L / 2 - 0.5
    with BagWriter(path, arena=arena, force=force) as bag:
        for k, cells in enumerate(result.positions):
            sweep = k * result.record_every
            band = result.bands[max(sweep - 1, 0)] if len(result.bands) else (1, L // 2)
            beads = (band_midline(int(band[0]), int(band[1]), L) - centre) * cell_m
            bag.write_frame(round(sweep * sweep_s * 1e9), tracers_m=(cells - centre) * cell_m,
                            beads_m=beads)
