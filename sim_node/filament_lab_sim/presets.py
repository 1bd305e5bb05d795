"""Named parameter sets: the paper's simulation, its parameter grid, robot and worm scales, and
the robot design atlas of the paper's last figure.

Units come from each preset's geometry. Robot: σ = 45 mm bots, 20 mm tracers, 1.2 m arena. Worm:
0.7 mm grains taken as 0.5 σ (σ = 1.4 mm, about a blackworm's width), 35 mm dish. τ̃ is chosen so
that the simulated crossing time t* ≈ 70 τ̃ of the paper matches the experiments' t* (robots
≈ 5 s, worms ≈ 120 s). The paper's own runs are dimensionless: the ``paper`` preset takes σ = 1 mm
and τ̃ = 1 s so that bags carry metres and seconds.
"""

from __future__ import annotations

import numpy as np

from .model import ParameterError, SimParams

#: The paper's sweep (Methods): 4 lengths × 10 stiffnesses × 5 tracer numbers.
PAPER_GRID = {
    "n_beads": (9, 18, 28, 37),
    "kappa": tuple(float(k) for k in np.round(np.logspace(-2, 1, 10), 4)),
    "n_tracers": (50, 100, 250, 500, 600),
}

_ROBOT = dict(length_unit_m=0.045, time_unit_s=0.13, arena_diameter=1.2 / 0.045,
              tracer_diameter=0.020 / 0.045, n_tracers=120, n_reinjectors=9, n_beads=10)

PRESETS: dict[str, dict] = {
    "paper": dict(),
    "robot": dict(_ROBOT),
    "worm": dict(length_unit_m=1.4e-3, time_unit_s=3.4, arena_diameter=35 / 1.4,
                 tracer_diameter=0.5, n_tracers=120, n_reinjectors=0, n_beads=18,
                 record_every=0.5),
    "atlas_linear": dict(_ROBOT, n_beads=14, kappa=3.0),
    "atlas_split_tail": dict(_ROBOT, n_beads=12, kappa=3.0, topology="split_tail",
                             topology_args={"branch": 3}),
    "atlas_starfish": dict(_ROBOT, n_beads=13, kappa=3.0, topology="starfish",
                           topology_args={"arms": 3, "arm_beads": 4}),
    "atlas_snake_slow": dict(_ROBOT, n_beads=14, kappa=3.0, topology="snake",
                             topology_args={"head_f_p": 0.3}),
    "atlas_snake_heavy": dict(_ROBOT, n_beads=14, kappa=3.0, topology="snake",
                              topology_args={"head_f_p": 1.0, "head_gamma": 4.0}),
    "atlas_scoop": dict(_ROBOT, n_beads=14, kappa=10.0, topology="scoop",
                        topology_args={"curvature_rad": 0.15}),
}


def preset(name: str) -> SimParams:
    """The parameters of a named preset.

    Raises:
        ParameterError: Unknown name.
    """
    if name not in PRESETS:
        raise ParameterError(f"unknown preset {name!r}; known: {', '.join(PRESETS)}")
    return SimParams(**PRESETS[name], preset=name)


def paper_grid(*, replicas: int = 5) -> list[SimParams]:
    """Every run of the paper's sweep: 4 N × 10 κ × 5 N_t × ``replicas`` seeds."""
    return [SimParams(n_beads=int(n), kappa=k, n_tracers=int(nt), seed=seed, preset="paper")
            for n in PAPER_GRID["n_beads"] for k in PAPER_GRID["kappa"]
            for nt in PAPER_GRID["n_tracers"] for seed in range(replicas)]
