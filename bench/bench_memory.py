"""Memory of the live stack over a long run: sim_node → analysis_node + recorder.

Starts the three nodes on a private ROS domain (the paper's system, N_t = 600, a frame every
0.5 τ̃ paced to 10 frames/s), samples each process's resident memory (VmRSS) every
``--every`` seconds for ``--minutes``, and prints the table and, per node, the ratio of the
mean RSS of the last tenth of the run to that of the second tenth (after warm-up): flat memory
reads 1.00. The recorder's bag goes to a temporary directory that is removed afterwards.

    .venv/bin/python bench/bench_memory.py --minutes 60
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import ros_env, start_node, stop_nodes


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=60.0, help="run length (min)")
    parser.add_argument("--every", type=float, default=30.0, help="sampling period (s)")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="filament-lab-memory-"))
    env = ros_env(215, tmp)

    def start(exe: str, *params: str) -> subprocess.Popen:
        return start_node([exe], env=env, log=tmp / f"{exe}.log", params=params)

    procs = {
        "recorder": start("recorder", f"output:={tmp / 'bag'}"),
        "analysis_node": start("analysis_node"),
    }
    time.sleep(2)
    procs["sim_node"] = start("sim_node", "preset:=paper", "record_every:=0.5",
                              "real_time_factor:=5.0", "wait_for_subscribers:=2")
    samples: list[tuple[float, dict[str, float]]] = []
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < args.minutes * 60:
            time.sleep(args.every)
            dead = [n for n, p in procs.items() if p.poll() is not None]
            if dead:
                print(f"stopped early: {', '.join(dead)}", file=sys.stderr)
                break
            row = {name: rss_mb(p.pid) for name, p in procs.items()}
            samples.append((time.monotonic() - t0, row))
            print(f"{samples[-1][0] / 60:6.1f} min  " +
                  "  ".join(f"{n} {v:7.1f} MB" for n, v in row.items()), flush=True)
    finally:
        stop_nodes([procs[name] for name in ("sim_node", "analysis_node", "recorder")])
        size = sum(f.stat().st_size for f in (tmp / "bag").glob("*")) / 1e6
        shutil.rmtree(tmp, ignore_errors=True)
    n = len(samples)
    if n >= 10:
        second = samples[n // 10: 2 * n // 10]
        last = samples[-max(n // 10, 1):]
        print(f"\nrun {samples[-1][0] / 60:.1f} min, bag {size:.0f} MB; "
              "RSS last tenth / second tenth:")
        for name in procs:
            a = sum(r[name] for _, r in second) / len(second)
            b = sum(r[name] for _, r in last) / len(last)
            print(f"  {name:14s} {a:7.1f} MB -> {b:7.1f} MB   ratio {b / a:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
