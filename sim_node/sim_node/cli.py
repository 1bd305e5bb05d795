"""``filament-lab toy`` (the sweeping model), and the ``sim`` / ``sweep`` entries of issue 3."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from bags.cli import add_stub
from bags.errors import FilamentLabError

if TYPE_CHECKING:
    from .sweeping import SweepResult


def register_sim(subparsers: argparse._SubParsersAction) -> None:
    """``sim`` arrives with the Brownian-dynamics engine."""
    add_stub(subparsers, "sim", help="Brownian-dynamics run recorded to MCAP (T in τ̃)", issue=3,
             title="the Brownian-dynamics engine")


def register_sweep(subparsers: argparse._SubParsersAction) -> None:
    """``sweep`` runs simulator parameter grids on Dask."""
    add_stub(subparsers, "sweep", help="parameter sweep of the simulator on Dask", issue=3,
             title="the Brownian-dynamics engine")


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
    parser.add_argument("--L", type=int, default=100, help="grid side in cells (default 100)")
    parser.add_argument("--nt", type=int, default=800, help="number of tracers N_t (default 800)")
    parser.add_argument("--w", type=int, default=5,
                        help="half-width w of the SI rule in cells; W = 2w+1 (default 5)")
    parser.add_argument("--sweeps", type=int, default=400, help="number of sweeps (default 400)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--out", type=Path, required=True, help="CSV file to write")
    parser.add_argument("--bag", type=Path, help="also write a rosbag2 MCAP directory")
    parser.add_argument("--cell-m", type=float, default=0.01,
                        help="cell size in metres for --bag (default 0.01)")
    parser.add_argument("--sweep-s", type=float, default=1.0,
                        help="seconds per sweep for --bag (default 1)")
    parser.add_argument("--record-every", type=int, default=1,
                        help="sweeps between recorded frames for --bag (default 1)")
    parser.add_argument("--force", action="store_true", help="replace existing outputs")
    parser.set_defaults(func=_toy)


def _toy(args: argparse.Namespace) -> int:
    from bags.writer import prepare_output

    from .sweeping import SweepHalted, run_sweeping
    from .toybag import write_toy_bag

    for name in ("cell_m", "sweep_s"):
        if not getattr(args, name) > 0:
            raise FilamentLabError(f"--{name.replace('_', '-')} must be positive")
    if args.record_every < 1:
        raise FilamentLabError("--record-every must be at least 1")
    for path in (args.out, args.bag):
        if path is not None and path.exists() and not args.force:
            prepare_output(path, force=False)
    try:
        result = run_sweeping(L=args.L, n_tracers=args.nt, w=args.w, n_sweeps=args.sweeps,
                              seed=args.seed, record_every=args.record_every if args.bag else 0)
    except ValueError as err:
        raise FilamentLabError(str(err)) from None
    prepare_output(args.out, force=args.force)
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


def write_csv(path: Path, result: SweepResult) -> None:
    """Write the design's CSV: sweep, mean_cluster_size, n_clusters (row 0 before any sweep)."""
    with Path(path).open("w") as stream:
        stream.write("sweep,mean_cluster_size,n_clusters\n")
        for sweep, (mean, count) in enumerate(zip(result.mean_cluster_size, result.n_clusters)):
            stream.write(f"{sweep},{mean:.9g},{int(count)}\n")
