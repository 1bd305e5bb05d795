"""Brownian-dynamics throughput on one core: filament-lab's engine against LAMMPS.

Both integrate the same initial configuration (written out as a LAMMPS data file) with the same
potentials: WCA via lj/cut at 2^(1/6) σ_ij with shift, bond_style harmonic K = k_b/2 = 2000,
angle_style harmonic K = κ/2 at 180°, special_bonds lj 0 1 1, walls as unintegrated atoms. They
share dt = 1e-4 and a 0.3 σ bin neighbour skin rebuilt on displacement (`check yes`). LAMMPS
uses fix brownian, with `rng none` for the athermal tracers. Its build has no fix propel/bond,
so fix propel/self (velocity mode) stands in as a per-bead active force of the same cost. Sizes
are N = 37 with N_t = 600, 2 000 and 6 000, the arena scaled to keep the tracer area fraction,
all from fresh (uniform) states, and N_t = 600 from a developed one (the plateau at 20 000 τ̃,
tracers packed in clusters against the wall), since a whole run is not a fresh state.
Target: at least 2× LAMMPS at every size. Each engine runs three times, alternating, and its
best rate counts: the machines are shared and single runs vary by ±30 %.

Needs `pip install -r bench/requirements.txt` (lammps, mpich); without LAMMPS it times filament-lab
alone. ``--paper-length`` also times a full 25 M-step run (N = 37, N_t = 600).
"""

from __future__ import annotations

import argparse
import ctypes
import glob
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from filament_lab_sim.model import SimParams
from filament_lab_sim.presets import PAPER_GRID
from filament_lab_sim.run import Simulation

SIZES = (600, 2000, 6000)
PLATEAU = Path(__file__).resolve().parents[1] / "tests" / "sim_node" / "data" / \
    "steady_paper_20000.npz"


def params_for(n_tracers: int) -> SimParams:
    return SimParams(n_tracers=n_tracers, arena_diameter=50.0 * np.sqrt(n_tracers / 600), seed=1)


REPEATS = 3


def time_ours(sim: Simulation, steps: int) -> float:
    sim.run(2_000)
    start = time.perf_counter()
    sim.run(steps)
    return steps / (time.perf_counter() - start)


def write_lammps_data(sim: Simulation, path: Path) -> None:
    p = sim.params
    n_mob, n_static = len(sim.pos), len(sim.static)
    half = p.arena_diameter / 2 + 2
    lines = ["filament-lab configuration", "",
             f"{n_mob + n_static} atoms", f"{len(sim.bonds)} bonds", f"{len(sim.triplets)} angles",
             "3 atom types", "1 bond types", "1 angle types", "",
             f"{-half} {half} xlo xhi", f"{-half} {half} ylo yhi", "-0.5 0.5 zlo zhi", "",
             "Masses", "", "1 1.0", "2 1.0", "3 1.0", "", "Atoms # angle", ""]
    for i, (x, y) in enumerate(sim.pos):
        kind, mol = (1, 1) if i < sim.n_beads else (2, 0)
        lines.append(f"{i + 1} {mol} {kind} {x:.12f} {y:.12f} 0.0")
    for k, (x, y) in enumerate(sim.static):
        lines.append(f"{n_mob + k + 1} 0 3 {x:.12f} {y:.12f} 0.0")
    lines += ["", "Bonds", ""]
    lines += [f"{b + 1} 1 {i + 1} {j + 1}" for b, (i, j) in enumerate(sim.bonds)]
    lines += ["", "Angles", ""]
    lines += [f"{t + 1} 1 {i + 1} {j + 1} {k + 1}" for t, (i, j, k) in enumerate(sim.triplets)]
    path.write_text("\n".join(lines) + "\n")


def lammps_input(data: Path, p: SimParams) -> str:
    c = 2 ** (1 / 6)
    s_bt = 0.5 * (1 + p.tracer_diameter)
    return f"""
units lj
dimension 2
atom_style angle
boundary f f p
read_data {data}
pair_style lj/cut {c:.6f}
pair_modify shift yes
pair_coeff 1 1 1.0 1.0 {c:.6f}
pair_coeff 1 3 1.0 1.0 {c:.6f}
pair_coeff 2 2 1.0 {p.tracer_diameter} {c * p.tracer_diameter:.6f}
pair_coeff 1 2 1.0 {s_bt} {c * s_bt:.6f}
pair_coeff 2 3 1.0 {s_bt} {c * s_bt:.6f}
pair_coeff 3 3 0.0 1.0 0.0
bond_style harmonic
bond_coeff 1 {p.k_bond / 2} 1.0
angle_style harmonic
angle_coeff 1 {p.kappa / 2} 180.0
special_bonds lj 0.0 1.0 1.0
neighbor {p.skin} bin
neigh_modify every 1 delay 0 check yes exclude type 3 3
group beads type 1
group tracers type 2
fix thermal beads brownian {p.kT} 12345 gamma_t 1.0
fix athermal tracers brownian 1.0 12345 gamma_t {p.tracer_gamma} rng none
fix active beads propel/self velocity {p.f_p}
fix flat all enforce2d
timestep {p.dt}
thermo 0
run 0
"""


def load_lammps():
    import importlib.util

    if importlib.util.find_spec("lammps") is None:
        return None
    for lib in glob.glob(os.path.join(sys.prefix, "lib", "libmpi.so.12*")):
        ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
        break
    from lammps import lammps

    return lammps


def time_lammps(lammps, sim: Simulation, steps: int, work: Path) -> float:
    data = work / f"data_{sim.params.n_tracers}.lmp"
    write_lammps_data(sim, data)
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    for line in lammps_input(data, sim.params).strip().splitlines():
        lmp.command(line)
    lmp.command("run 1000")
    start = time.perf_counter()
    lmp.command(f"run {steps}")
    rate = steps / (time.perf_counter() - start)
    lmp.close()
    return rate


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paper-length", action="store_true",
                        help="also time a full 25 M-step paper run (about 2.5 min)")
    parser.add_argument("--rate-only", type=int, metavar="STEPS", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.rate_only:  # one worker of the two-core measurement below
        print(time_ours(Simulation(params_for(600)), args.rate_only))
        return 0
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    lammps = load_lammps()
    if lammps is None:
        print("LAMMPS not installed (pip install -r bench/requirements.txt): ours only")
    rates = {}
    with tempfile.TemporaryDirectory() as tmp:
        for n_tracers in SIZES:
            ours_steps = {600: 300_000, 2000: 150_000, 6000: 60_000}[n_tracers]
            # This machine is shared: alternate the two engines and keep each one's best.
            ours, theirs = 0.0, 0.0
            for _ in range(REPEATS):
                if lammps:
                    theirs = max(theirs, time_lammps(lammps, Simulation(params_for(n_tracers)),
                                                     ours_steps // 10, Path(tmp)))
                sim = Simulation(params_for(n_tracers))
                ours = max(ours, time_ours(sim, ours_steps))
            rates[n_tracers] = ours
            ratio = f"{ours / theirs:5.2f}x" if theirs else "  n/a"
            print(f"N_t = {n_tracers:5d} (D = {sim.params.arena_diameter:5.1f} σ): "
                  f"filament-lab {ours:9.0f} steps/s, LAMMPS "
                  f"{theirs if theirs else float('nan'):9.0f} steps/s, ratio {ratio} "
                  "(target >= 2x)")
        # A developed state (the plateau at 20 000 τ̃, clusters against the wall; the
        # committed test checkpoint), both engines from the same positions.
        ours, theirs = 0.0, 0.0
        for _ in range(REPEATS):
            if lammps:
                theirs = max(theirs, time_lammps(lammps, Simulation.resume(PLATEAU), 30_000,
                                                 Path(tmp)))
            ours = max(ours, time_ours(Simulation.resume(PLATEAU), 300_000))
        rates["plateau"] = ours
        ratio = f"{ours / theirs:5.2f}x" if theirs else "  n/a"
        print(f"N_t =   600 on the plateau (20 000 τ̃): filament-lab {ours:9.0f} steps/s, LAMMPS "
              f"{theirs if theirs else float('nan'):9.0f} steps/s, ratio {ratio}")
    # Two runs at once, one per core (as `filament-lab sweep` runs them): each one's rate
    # against one run alone, measured, not assumed.
    workers = [subprocess.Popen([sys.executable, __file__, "--rate-only", "300000"],
                                stdout=subprocess.PIPE, text=True) for _ in range(2)]
    pair = [float(w.communicate()[0]) for w in workers]
    alone = time_ours(Simulation(params_for(600)), 300_000)
    both = sum(pair) / alone
    print(f"two runs at once: {pair[0]:.0f} and {pair[1]:.0f} steps/s against {alone:.0f} alone: "
          f"the two cores give {both:.2f}x one core")
    if args.paper_length:
        sim = Simulation(params_for(600))
        start = time.perf_counter()
        sim.run(25_000_000)
        wall = time.perf_counter() - start
        rates["paper"] = 25e6 / wall
        print(f"paper-length run, 25 M steps: {wall:.0f} s ({25e6 / wall:.0f} steps/s; "
              "target <= 180 s)")
    # The paper's grid (4 N × 5 N_t; κ barely changes the cost): time every point's fresh state
    # and sum 25 M steps per run over 10 κ × 5 replicas.
    grid_s = 0.0
    for n in PAPER_GRID["n_beads"]:
        for nt in PAPER_GRID["n_tracers"]:
            sim = Simulation(SimParams(n_beads=n, n_tracers=nt, seed=1))
            grid_s += 25e6 / time_ours(sim, 50_000) * len(PAPER_GRID["kappa"]) * 5
    print(f"the paper's sweep (1 000 runs of 25 M steps) from its 20 sizes' fresh-state rates: "
          f"{grid_s / 3600:.1f} h on one core, {grid_s / 3600 / both:.1f} h on both (one run "
          f"per core, at the measured {both:.2f}x)")
    slow = rates[600] / rates["paper"] if "paper" in rates else rates[600] / rates["plateau"]
    what = "a whole paper-length run" if "paper" in rates else "the plateau state"
    print(f"{what} averages {slow:.2f}x the fresh time per step: allow "
          f"{slow * grid_s / 3600:.1f} h and {slow * grid_s / 3600 / both:.1f} h")
    return 0


if __name__ == "__main__":
    sys.exit(main())
