"""``filament-lab sim`` (Brownian dynamics into a bag) and ``toy`` (the sweeping model)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from filament_lab_bags.errors import FilamentLabError, check_writable, not_a_file
from filament_lab_bags.values import path_arg, real_arg, whole_arg

if TYPE_CHECKING:
    from .sweeping import SweepResult


def register_sim(subparsers: argparse._SubParsersAction) -> None:
    """Add ``sim``: a Brownian-dynamics run recorded to a rosbag2 MCAP directory."""
    from .presets import PRESETS

    parser = subparsers.add_parser(
        "sim",
        help="Brownian-dynamics run of an active filament and tracers, recorded to MCAP",
        description=(
            "Brownian-dynamics simulation of the paper (Methods, SI section 2). The simulator "
            "works in σ (bead diameter), τ̃ = σ²γ/kT and kT; the bag is in metres and seconds "
            "through length_unit_m and time_unit_s. --duration is in τ̃ (dt = 1e-4 τ̃, so "
            "2 500 τ̃ is 25 million steps, about 2 minutes; the paper preset reaches its ⟨s⟩ "
            "plateau after about 10 000 τ̃). Keys for --set: "
            "n_beads, n_tracers, kappa (kT), f_p (kT/σ), arena_diameter (σ), n_reinjectors, "
            "seed, record_every (τ̃), length_unit_m, time_unit_s, dt, tracer_diameter (σ), "
            "tracer_gamma, k_bond, kT, skin (σ), topology, topology_args (JSON)."
        ),
    )
    parser.add_argument("--preset", help="one of: " + ", ".join(PRESETS) + " (default paper)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a parameter (repeatable)")
    parser.add_argument("--duration", type=real_arg, required=True, help="simulated time T in τ̃")
    parser.add_argument("--out", type=path_arg, required=True, help="bag directory to write")
    parser.add_argument("--force", action="store_true", help="replace an existing --out")
    parser.add_argument("--checkpoint", type=path_arg,
                        help="checkpoint file (.npz), written every --checkpoint-every steps "
                             "and at the end; an existing one needs --force, unless it is the "
                             "--resume file, which the run then continues in place")
    parser.add_argument("--checkpoint-every", type=whole_arg,
                        help="steps between checkpoints (default 1e6)")
    parser.add_argument("--resume", type=path_arg,
                        help="continue bit-identically from a checkpoint (parameters come "
                             "from it; --out is a new bag starting at the resumed time)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=_sim)


def _sim(args: argparse.Namespace) -> int:
    import sys

    from filament_lab_bags.writer import BagWriter, refuse_existing
    from tqdm import tqdm

    from .model import parse_set, steps_in
    from .presets import preset
    from .run import Simulation, SimulationError, record

    if not (args.duration > 0 and math.isfinite(args.duration)):
        raise FilamentLabError(f"--duration must be a positive number of τ̃, got {args.duration}")
    if args.checkpoint_every is not None and args.checkpoint is None:
        raise FilamentLabError("--checkpoint-every goes with --checkpoint FILE.npz")
    if args.checkpoint_every is None:
        args.checkpoint_every = 1_000_000
    if args.checkpoint_every < 1:
        raise FilamentLabError("--checkpoint-every must be at least 1")
    if args.out.suffix == ".mcap":
        raise FilamentLabError(f"--out {args.out}: a bag is a folder (its .mcap goes inside); "
                               "drop the .mcap")
    refuse_existing(args.out, force=args.force, kind="bag",
                    keep=(args.resume,) if args.resume is not None else ())
    if args.checkpoint is not None:
        _check_checkpoint_path(args.checkpoint, resume=args.resume, force=args.force)
    if args.resume is not None:
        if args.set or args.preset is not None:
            raise FilamentLabError("--set and --preset cannot change a resumed run (its "
                                   "parameters come from the checkpoint)")
        if not args.resume.is_file():
            raise FilamentLabError(not_a_file(args.resume, "checkpoint"))
        sim = Simulation.resume(args.resume)
    else:
        base = preset(args.preset or "paper")
        updates = parse_set(args.set, base)
        sim = Simulation(base.with_updates(updates))
        if "record_every" in updates and sim.params.record_every != updates["record_every"]:
            print(f"filament-lab sim: warning: record_every {updates['record_every']:g} τ̃ is "
                  f"not a whole number of steps dt = {sim.params.dt:g} τ̃: frames come every "
                  f"{sim.params.record_every:.6g} τ̃ (as /arena says)", file=sys.stderr)
    steps = steps_in(args.duration, sim.params.dt, name="--duration")
    bar = tqdm(total=steps, unit="step", unit_scale=True, disable=args.quiet, file=sys.stderr,
               desc=f"sim {sim.params.preset}", smoothing=0.1)
    with BagWriter(args.out, arena=sim.arena(), force=args.force) as bag:
        try:
            timing = record(sim, bag, duration=args.duration, checkpoint=args.checkpoint,
                            checkpoint_every=args.checkpoint_every,
                            progress=_Progress(bar, sim))
        except SimulationError as err:  # one line: the bar goes, the bag stays and says so
            bar.leave = False
            bar.close()
            raise SimulationError(f"{err}; {args.out} keeps the {bag.n_frames} frame(s) "
                                  "recorded before it") from None
        except KeyboardInterrupt:  # Ctrl-C: what was kept, and how to go on
            bar.leave = False
            bar.close()
            kept = (f"{args.out} keeps the {bag.n_frames} frame(s) recorded, to t = "
                    f"{sim.time:.4g} τ̃")
            if args.checkpoint is not None:
                kept += f"; --resume {args.checkpoint} continues the run"
            raise KeyboardInterrupt(kept) from None
        finally:
            bar.close()
    if not args.quiet:
        print(f"{timing['steps']} steps, t = {sim.time:.1f} τ̃, {timing['steps_per_s']:.0f} "
              f"steps/s -> {args.out}")
    return 0


def _check_checkpoint_path(path: Path, *, resume: Path | None, force: bool) -> None:
    """Before any step: the checkpoint's folder exists, and an existing checkpoint is replaced
    only with ``--force`` or when it is the one being resumed (a run continued in place).

    Raises:
        FilamentLabError: The folder is missing, the path is a folder, or the file exists.
    """
    if path.suffix != ".npz":  # numpy would write NAME.npz beside the name that was checked
        raise FilamentLabError(f"--checkpoint {path}: name an .npz file (runs/long.npz)")
    if not path.parent.is_dir():
        raise FilamentLabError(f"--checkpoint {path}: the folder {path.parent} does not exist")
    check_writable(path)
    if path.is_dir():
        raise FilamentLabError(f"--checkpoint {path} is a folder; name the checkpoint file "
                               "(runs/long.npz)")
    resumed = resume is not None and path.resolve() == resume.resolve()
    if path.exists() and not (force or resumed):
        raise FilamentLabError(f"--checkpoint {path} exists; pass --force to overwrite it")


class _Progress:
    """tqdm updates with the simulated time in τ̃."""

    def __init__(self, bar, sim) -> None:  # noqa: ANN001
        self.bar, self.sim = bar, sim

    def update(self, steps: int) -> None:
        self.bar.set_postfix_str(f"t = {self.sim.time:.1f} τ̃", refresh=False)
        self.bar.update(steps)


def register_toy(subparsers: argparse._SubParsersAction) -> None:
    """Add ``toy``: the sweeping model of the paper's Methods and SI section 5."""
    parser = subparsers.add_parser(
        "toy",
        help="the paper's sweeping model on an L × L periodic grid",
        description=(
            "Sweeping model (units: grid cells and sweeps). Each sweep moves the tracers of a "
            "random horizontal or vertical band out of it: x−w < x_t < x goes to x−w−1 and "
            "x ≤ x_t < x+w to x+w+1, sliding on past occupied sites; the band is W = 2w+1 "
            "cells wide. Writes a CSV with columns sweep, mean_cluster_size, n_clusters "
            "(row 0 = before the first sweep); --bag also records the grid as /tracers frames "
            "(one cell = --cell-m metres, one sweep = --sweep-s seconds) and the band's "
            "midline as /chain, so `filament-lab reprocess` applies unchanged."
        ),
    )
    parser.add_argument("--L", type=whole_arg, default=100, help="grid side in cells (default 100)")
    parser.add_argument("--nt", type=whole_arg, default=800,
                        help="number of tracers N_t (default 800)")
    parser.add_argument("--w", type=whole_arg, default=5,
                        help="half-width w of the SI rule in cells; W = 2w+1 (default 5)")
    parser.add_argument("--sweeps", type=whole_arg, default=400,
                        help="number of sweeps (default 400)")
    parser.add_argument("--seed", type=whole_arg, default=0, help="random seed (default 0)")
    parser.add_argument("--out", type=path_arg, required=True, help="CSV file to write")
    parser.add_argument("--bag", type=path_arg, help="also write a rosbag2 MCAP directory")
    parser.add_argument("--cell-m", type=real_arg, default=0.01,
                        help="cell size in metres for --bag (default 0.01)")
    parser.add_argument("--sweep-s", type=real_arg, default=1.0,
                        help="seconds per sweep for --bag (default 1)")
    parser.add_argument("--record-every", type=whole_arg, default=1,
                        help="sweeps between recorded frames for --bag (default 1)")
    parser.add_argument("--force", action="store_true", help="replace existing outputs")
    parser.set_defaults(func=_toy)


def _toy(args: argparse.Namespace) -> int:
    from filament_lab_bags.writer import prepare_output, refuse_existing

    from .sweeping import SweepHalted, run_sweeping
    from .toybag import write_toy_bag

    for name in ("cell_m", "sweep_s"):
        if not (getattr(args, name) > 0 and math.isfinite(getattr(args, name))):
            raise FilamentLabError(f"--{name.replace('_', '-')} must be a positive number")
    # The bag's arena (L cells) within the contract's 1e-12…1e12 m, a sweep a whole number of
    # the stamps' nanoseconds at least.
    if args.bag is not None and not (1e-9 <= args.cell_m <= 1e3 and args.sweep_s >= 1e-6):
        raise FilamentLabError(f"--cell-m must be from 1e-9 to 1e3 m and --sweep-s at least "
                               f"1e-6 s for --bag, got {args.cell_m:g} m and {args.sweep_s:g} s")
    if not 0 <= args.seed < 2**63:
        raise FilamentLabError(f"--seed must be in 0 … 2^63 − 1, got {args.seed}")
    if args.bag is not None and args.sweeps * args.sweep_s > 1e9:  # int64 nanosecond stamps
        raise FilamentLabError(f"--sweeps × --sweep-s = {args.sweeps * args.sweep_s:g} s does not "
                               "fit a bag's nanosecond stamps (at most 1e9 s)")
    if args.record_every < 1:
        raise FilamentLabError("--record-every must be at least 1")
    refuse_existing(args.out, force=args.force, kind="file", marker=CSV_HEADER)
    if args.bag is not None:
        refuse_existing(args.bag, force=args.force, kind="bag")
    try:
        result = run_sweeping(L=args.L, n_tracers=args.nt, w=args.w, n_sweeps=args.sweeps,
                              seed=args.seed, record_every=args.record_every if args.bag else 0)
    except ValueError as err:
        raise FilamentLabError(str(err)) from None
    prepare_output(args.out, force=args.force, kind="file", marker=CSV_HEADER)
    write_csv(args.out, result)
    if args.bag is not None:
        write_toy_bag(args.bag, result, L=args.L, w=args.w, seed=args.seed, cell_m=args.cell_m,
                      sweep_s=args.sweep_s, force=args.force)
    if result.halted_at is not None:
        raise SweepHalted(
            f"no free site left along the sweep direction at sweep {result.halted_at + 1}; "
            f"{args.out} holds sweeps 0..{result.halted_at}"
        )
    final = result.mean_cluster_size[-1]
    print(f"{args.sweeps} sweeps, final ⟨s⟩ = {final:.3f} -> {args.out}"
          + (f", {args.bag}" if args.bag else ""))
    return 0


#: The toy CSV's header (the design's columns): what marks an earlier output --force replaces.
CSV_HEADER = "sweep,mean_cluster_size,n_clusters"


def write_csv(path: Path, result: SweepResult) -> None:
    """Write the design's CSV: sweep, mean_cluster_size, n_clusters (row 0 before any sweep)."""
    with Path(path).open("w") as stream:
        stream.write(CSV_HEADER + "\n")
        for sweep, (mean, count) in enumerate(zip(result.mean_cluster_size, result.n_clusters)):
            stream.write(f"{sweep},{mean:.9g},{int(count)}\n")
