"""Run a filament-lab sweep on a SLURM cluster: dask-jobqueue submits the Dask workers as jobs.

Copy this file, set the partition and account, and run it on the login node (in a ``tmux``):

    pip install dask-jobqueue
    python slurm_sweep.py sweeps/fig3.yaml --partition cpu --account myproject --jobs 40

Each job is one single-threaded worker (the engine is one core per run). The sweep folder must be
on a file system the compute nodes share (``$HOME`` or a project space, not node-local ``/tmp``).
Jobs end at their walltime in the middle of runs; that costs nothing but the segment in
progress: the run is handed to another worker and continues from its last checkpoint
(``checkpoint_every`` τ̃ of simulation, 1 000 τ̃ ≈ 40 s of one core at N = 37). Stopping this
script (Ctrl-C) and starting it again continues the sweep the same way.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def make_cluster(*, partition: str, account: str | None, walltime: str,
                 memory: str = "2GiB") -> Any:
    """A SLURMCluster whose every job is one single-threaded worker process."""
    from dask_jobqueue import SLURMCluster

    return SLURMCluster(
        queue=partition, account=account, cores=1, processes=1, memory=memory,
        walltime=walltime, python=sys.executable,
        # Retire a worker a few minutes before SLURM kills it; its run goes on elsewhere.
        worker_extra_args=["--lifetime", _lifetime(walltime),
                           "--lifetime-stagger", "2m"],
        log_directory="slurm-logs",
    )


def _lifetime(walltime: str) -> str:
    """The walltime ``H:MM:SS`` less ten minutes, as a Dask duration (``3h50m``)."""
    hours, minutes, seconds = (int(part) for part in walltime.split(":"))
    total = max(hours * 60 + minutes + seconds // 60 - 10, 5)
    return f"{total // 60}h{total % 60}m"


def main(argv: list[str] | None = None) -> int:
    from filament_lab.sweep import load_config, run_sweep

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path, help="the sweep YAML (filament-lab sweep --help)")
    parser.add_argument("--partition", required=True, help="SLURM partition (queue)")
    parser.add_argument("--account", help="SLURM account to charge")
    parser.add_argument("--jobs", type=int, default=10, help="worker jobs at most (default 10)")
    parser.add_argument("--walltime", default="04:00:00", help="per job, H:MM:SS (default 4 h)")
    args = parser.parse_args(argv)
    config = load_config(args.config)  # every value checked before a job is submitted
    cluster = make_cluster(partition=args.partition, account=args.account,
                           walltime=args.walltime)
    cluster.adapt(minimum=0, maximum=args.jobs)
    try:
        path, finished, failed = run_sweep(config, scheduler=cluster.scheduler_address,
                                           report_line=print)
    finally:
        cluster.close()
    print(f"{finished} runs finished, {failed} failed -> {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
