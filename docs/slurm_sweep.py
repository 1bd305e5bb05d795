"""Run a filament-lab sweep on a SLURM cluster: dask-jobqueue submits the Dask workers as jobs.

Copy this file, set the partition and account, and run it on the login node (in a ``tmux``):

    pip install dask-jobqueue
    python slurm_sweep.py sweeps/fig3.yaml --partition cpu --account myproject --jobs 40

Each job is one single-threaded worker (the engine is one core per run). The sweep folder must be
on a file system the compute nodes share (``$HOME`` or a project space, not node-local ``/tmp``).
Jobs end at their walltime in the middle of runs; that costs nothing but the segment in
progress: the run is handed to another worker and continues from its last checkpoint
(``checkpoint_every`` τ̃ of simulation, 1 000 τ̃ ≈ 40 s of one core at N = 37). Stopping this
script (Ctrl-C) and starting it again continues the sweep the same way. A worker job that ends
before its worker ever connected (a wrong interpreter, a module missing on the nodes) stops the
script with one line from that job's log, instead of a sweep that waits without a word.

tests/filament_lab/test_slurm.py runs this file against a real single-node SLURM: a sweep, a job
cancelled mid-run (the run is redone from its checkpoint, nothing lost or duplicated), a job
whose walltime ends mid-run, and a worker that cannot start.
"""

from __future__ import annotations

import _thread
import argparse
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any


def make_cluster(*, partition: str, account: str | None, walltime: str,
                 memory: str = "2GiB", python: str = sys.executable,
                 log_directory: str = "slurm-logs") -> Any:
    """A SLURMCluster whose every job is one single-threaded worker process."""
    from dask_jobqueue import SLURMCluster

    return SLURMCluster(
        queue=partition, account=account, cores=1, processes=1, memory=memory,
        walltime=walltime, python=python,
        # Retire a worker a few minutes before SLURM kills it; its run goes on elsewhere.
        worker_extra_args=["--lifetime", _lifetime(walltime), "--lifetime-stagger", "2m"],
        log_directory=log_directory,
    )


def _lifetime(walltime: str) -> str:
    """The walltime ``H:MM:SS`` (or ``MM:SS``, SLURM's forms) less ten minutes, at least five,
    as a duration Dask reads (``230m``: Dask's parse_timedelta takes one number and a unit)."""
    try:
        parts = [int(part) for part in walltime.split(":")]
    except ValueError:
        parts = []
    if len(parts) not in (2, 3) or min(parts) < 0:
        raise SystemExit(f"slurm_sweep: --walltime {walltime!r} is not H:MM:SS")
    hours, minutes, seconds = [0] * (3 - len(parts)) + parts
    return f"{max(hours * 60 + minutes + seconds // 60 - 10, 5)}m"


class Watchdog(threading.Thread):
    """Stops the script when a worker job ends before any worker has connected: every job
    dying at start is a setup fault (the sweep would otherwise wait for ever). The reason is
    the last line of the job's log."""

    def __init__(self, cluster: Any, *, every_s: float = 2.0) -> None:
        super().__init__(daemon=True)
        self.cluster, self.every_s = cluster, every_s
        self.reason: str | None = None
        self.stopped = threading.Event()

    def run(self) -> None:
        while not self.stopped.wait(self.every_s):
            if self.cluster.scheduler_info.get("workers"):
                return  # a worker came: later job ends are walltimes and preemptions
            queued = _queued()
            for job in list(self.cluster.workers.values()):
                job_id = getattr(job, "job_id", None)
                if job_id and queued is not None and job_id not in queued:
                    self.reason = (f"worker job {job_id} ended before its worker connected: "
                                   f"{_last_log_line(self.cluster, job_id)}")
                    _thread.interrupt_main()
                    return


def _queued() -> set[str] | None:
    try:
        out = subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True,
                             timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return set(out.stdout.split()) if out.returncode == 0 else None


def _last_log_line(cluster: Any, job_id: str) -> str:
    folder = Path(cluster._dummy_job.log_directory or ".")  # the jobs' -e and -o folder
    for path in sorted(folder.glob(f"*{job_id}.err")) + sorted(folder.glob(f"*{job_id}.out")):
        lines = [line for line in path.read_text(errors="replace").splitlines() if line.strip()]
        if lines:
            return lines[-1].strip()
    return f"no log under {folder}"


def main(argv: list[str] | None = None) -> int:
    from filament_lab.sweep import load_config, run_sweep

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", type=Path, help="the sweep YAML (filament-lab sweep --help)")
    parser.add_argument("--partition", required=True, help="SLURM partition (queue)")
    parser.add_argument("--account", help="SLURM account to charge")
    parser.add_argument("--jobs", type=int, default=10, help="worker jobs at most (default 10)")
    parser.add_argument("--walltime", default="04:00:00", help="per job, H:MM:SS (default 4 h)")
    parser.add_argument("--python", default=sys.executable,
                        help="the interpreter the jobs run (default: this one)")
    parser.add_argument("--log-directory", default="slurm-logs",
                        help="where each job's .out and .err go (default slurm-logs)")
    args = parser.parse_args(argv)
    config = load_config(args.config)  # every value checked before a job is submitted
    _lifetime(args.walltime)  # a bad walltime is one line before any job
    import warnings

    warnings.filterwarnings("ignore", message="Port .* is already in use")  # the dashboard
    cluster = make_cluster(partition=args.partition, account=args.account,
                           walltime=args.walltime, python=args.python,
                           log_directory=args.log_directory)
    cluster.adapt(minimum=0, maximum=args.jobs)
    watchdog = Watchdog(cluster)
    watchdog.start()
    try:
        path, finished, failed = run_sweep(config, scheduler=cluster.scheduler_address,
                                           report_line=print)
    except (KeyboardInterrupt, SystemExit) as err:
        # dask-jobqueue turns SIGINT (Ctrl-C, and the watchdog's interrupt) into a silent
        # sys.exit(): either is said here, with an exit status that is not success.
        if watchdog.reason is not None:
            print(f"slurm_sweep: {watchdog.reason}", file=sys.stderr)
            return 2
        if isinstance(err, SystemExit) and err.code not in (None, 0):
            raise
        print("slurm_sweep: interrupted; the same command continues the sweep",
              file=sys.stderr)
        return 130
    finally:
        watchdog.stopped.set()
        cluster.close()
    print(f"{finished} runs finished, {failed} failed -> {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
