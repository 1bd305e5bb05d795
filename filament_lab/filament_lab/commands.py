"""The workflows' subcommands: ``sweep`` and ``compare`` (registered through the
``filament_lab.commands`` entry-point group, as every package's are)."""

from __future__ import annotations

import argparse
import ast
from importlib.util import find_spec
from pathlib import Path

from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.values import path_arg, real_arg, whole_arg


def _doc(module: str) -> str | None:
    """A module's docstring, read from its source without importing it: ``--help`` of any
    command builds every subparser, and importing figures or compare (numba, scipy) for their
    descriptions cost a second per call."""
    spec = find_spec(module)
    if spec is None or spec.origin is None:
        return None
    return ast.get_docstring(ast.parse(Path(spec.origin).read_text(encoding="utf-8")),
                             clean=False)


def register_sweep(subparsers: argparse._SubParsersAction) -> None:
    """Add ``sweep CONFIG``: parameter grids of the simulator or the sweeping model on Dask."""
    parser = subparsers.add_parser(
        "sweep", help="parameter sweep on Dask (one task per run; the same command continues it)",
        description=_doc("filament_lab.sweep"),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("config", type=path_arg, help="sweep YAML file (format above)")
    parser.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://host:8786 "
                        "(default: a LocalCluster with one worker per core)")
    parser.add_argument("--dry-run", action="store_true",
                        help="print the runs, where each stands, and the core-hours left "
                             "(the engine is timed here at each size); runs nothing")
    parser.add_argument("--force", action="store_true",
                        help="start the sweep over: delete every run in its out folder")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=_sweep)


def _sweep(args: argparse.Namespace) -> int:
    import os
    import sys

    from .sweep import check_out, load_config, plan, run_sweep, write_tables

    config = load_config(args.config)
    check_out(config, force=args.force, keep=(args.config,))
    if args.dry_run:
        from .sweep_estimate import dry_run

        workers = 1 if args.scheduler else (os.cpu_count() or 1)
        print("\n".join(dry_run(config, workers=workers)))
        return 0

    def say(text: str) -> None:
        print(f"filament-lab sweep: {text}", file=sys.stderr)

    import signal

    def stop(signum: int, frame: object) -> None:
        raise KeyboardInterrupt  # SIGTERM (SLURM's walltime, kill) stops as Ctrl-C does

    signal.signal(signal.SIGTERM, stop)

    try:
        path, finished, failed = run_sweep(config, scheduler=args.scheduler, force=args.force,
                                           progress=not args.quiet, report_line=say,
                                           keep=(args.config,))
    except KeyboardInterrupt:  # runs that ended while the workers stopped are in the table
        runs, done = plan(config)
        if Path(config["out"]).is_dir():
            write_tables(config, runs, done)
        say(f"interrupted: {len(done)} of {len(runs)} runs finished, in "
            f"{Path(config['out']) / 'sweep.csv'}; the same command continues the sweep")
        return 130
    if failed:
        raise FilamentLabError(f"{failed} of {finished + failed} runs failed (each named "
                               "above); the same command retries them")
    if not args.quiet:
        print(f"{finished} runs -> {path}")
    return 0


def register_compare(subparsers: argparse._SubParsersAction) -> None:
    """Add ``compare BAG --out DIR``: a recording against the matched simulation."""
    parser = subparsers.add_parser(
        "compare", help="reprocess a bag, simulate at matched ℓ_p/ℓ_c, ℓ_c/D and N_t, overlay",
        description=_doc("filament_lab.compare"),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bag", type=path_arg, help="bag directory or .mcap file")
    parser.add_argument("--out", type=path_arg, required=True,
                        help="output directory: measured/, simulated/, simulated_bag/, "
                             "compare.json, compare.png")
    parser.add_argument("--max-duration", type=real_arg, default=500.0,
                        help="longest matched simulation in τ̃ (default 500); a warning says "
                             "when that is fewer crossings t* than the recording has")
    parser.add_argument("--seed", type=whole_arg, default=0, help="simulation seed (default 0)")
    parser.add_argument("--force", action="store_true", help="replace an existing --out")
    parser.set_defaults(func=_compare)


def _compare(args: argparse.Namespace) -> int:
    from .compare import compare

    if not args.max_duration >= 10:  # compare's shortest simulation (compare.py)
        raise FilamentLabError(f"--max-duration must be at least 10 τ̃, the shortest run "
                               f"compare simulates, got {args.max_duration:g}")
    result = compare(args.bag, args.out, force=args.force, max_duration=args.max_duration,
                     seed=args.seed)
    import sys

    for warning in result["warnings"]:
        print(f"filament-lab compare: warning: {warning}", file=sys.stderr)
    m, s = result["measured"], result["simulated"]
    print(f"ℓ_p/ℓ_c {m['lp_over_lc']} (bag) vs {s['lp_over_lc']} (sim, κ = "
          f"{result['matched']['kappa']:.3g}); s_L {m['s_L']} vs {s['s_L']} -> {args.out}")
    return 0


def register_figures(subparsers: argparse._SubParsersAction) -> None:
    """Add ``figures DIR… --out FIG``: the paper's figures from sweeps, reports and bags."""
    parser = subparsers.add_parser(
        "figures", help="the paper's figures (Fig. 3, Fig. 4, τ/t*, Table S2, …) from sweeps, "
                        "reports and bags",
        description=_doc("filament_lab.figures"),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("inputs", type=path_arg, nargs="+", metavar="DIR",
                        help="sweep folders, reprocess output folders or bags")
    parser.add_argument("--out", type=path_arg, required=True,
                        help="output folder: the PNGs, table_s2.csv/.md, figures.json")
    parser.add_argument("--run", help="the run whose P(s) windows are drawn (its name; "
                        "default the run with the most frames)")
    parser.add_argument("--include-unsaturated", action="store_true",
                        help="also draw runs whose ⟨s⟩(t) has not saturated and that stopped "
                             "before their sweep's max_duration (a calibration sweep's short "
                             "runs), as open markers at the level they reached; they never "
                             "enter a fit")
    parser.add_argument("--kinematics", type=path_arg, nargs="+", metavar="DIR",
                        help="sweep folders of finely sampled reruns of the same points and "
                             "seeds (sweeps/kinematics): their t* readings stand in where a "
                             "run's summary lacks them")
    parser.add_argument("--readings", type=path_arg, metavar="DIR",
                        help="the runs read under the paper's other windows of W and link "
                             "rules (sweeps/readings, written by sweeps/make_readings.py): the "
                             "master curve under each window, Table S2 under each link rule")
    parser.add_argument("--force", action="store_true", help="replace an existing --out")
    parser.set_defaults(func=_figures)


def _figures(args: argparse.Namespace) -> int:
    from .figures import figures

    result = figures(args.inputs, args.out, force=args.force, run=args.run,
                     include_unsaturated=args.include_unsaturated, kinematics=args.kinematics,
                     readings=args.readings)
    master = result.get("master_curve")
    line = f"{len(result['runs'])} runs -> {args.out}"
    if master:
        lo, hi = master["W_exponent_ci95_bootstrap"] or master["W_exponent_ci95"]
        line += (f"; master curve ⟨s̃⟩_L ∝ (W/D)^{master['W_exponent']:.2f} "
                 f"(95 %: {lo:.2f}…{hi:.2f}, {master['n_runs']} runs at "
                 f"{master['n_points']} points)")
    print(line)
    return 0
