"""The sweep's overhead: runs per hour through `filament-lab sweep` against the sum of the same
runs' single-run times.

Baseline: each run of the grid done alone, one after the other, in this process, by the same
worker function (simulate in checkpointed segments, merge, reprocess), so the sum of their
times is what the sweep would cost with no Dask, no process start and no table writing. Then the
same grid through the command line on a LocalCluster of ``--workers`` workers. On a machine
with as many free cores as workers the ideal is ``workers`` × the baseline's runs per hour;
the printed efficiency is the measured rate over that ideal.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml
from filament_lab.sweep import expand, load_config
from filament_lab.sweep_run import run_point

BIN = Path(sys.executable).parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=8, help="runs in the grid (default 8)")
    parser.add_argument("--duration", type=float, default=200.0, help="τ̃ per run (default 200)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_sweep."))
    try:
        config = {"preset": "paper", "duration": args.duration,
                  "checkpoint_every": args.duration / 4, "out": str(tmp / "sweep"),
                  "replicas": args.runs, "set": {"n_tracers": 600, "record_every": 1.0}}
        (tmp / "sweep.yaml").write_text(yaml.safe_dump(config))
        specs = expand(load_config(tmp / "sweep.yaml"))
        run_point(dict(specs[0], overrides={**specs[0]["overrides"], "seed": 99}),
                  str(tmp / "warm"))  # compile / load the numba cache once
        t0 = time.perf_counter()
        for spec in specs:
            run_point(spec, str(tmp / "alone" / spec["name"]))
        alone = time.perf_counter() - t0
        t0 = time.perf_counter()
        subprocess.run([str(BIN / "filament-lab"), "sweep", str(tmp / "sweep.yaml"), "--quiet"],
                       check=True)
        swept = time.perf_counter() - t0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    rate_alone = len(specs) / alone * 3600
    rate_sweep = len(specs) / swept * 3600
    print(f"{len(specs)} runs of {args.duration:g} τ̃ (N = 37, N_t = 600)")
    print(f"  one after the other, in-process: {alone:.1f} s, {rate_alone:.0f} runs/h")
    print(f"  filament-lab sweep, {args.workers} workers: {swept:.1f} s, {rate_sweep:.0f} runs/h "
          f"(start-up included)")
    print(f"  ratio {rate_sweep / rate_alone:.2f}×; efficiency against {args.workers}× the "
          f"single-run rate: {rate_sweep / rate_alone / args.workers:.0%}")


if __name__ == "__main__":
    main()
