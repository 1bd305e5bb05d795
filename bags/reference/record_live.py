"""Record the live reference bag ``live/``: sim_node → analysis_node, both recorded.

Run ``.venv/bin/python bags/reference/record_live.py`` (``--force`` to replace it). The nodes run
as real processes on a private ROS domain on localhost: 4 τ̃ of the paper's system with
N_t = 150, a frame every 0.1 τ̃ (41 frames). The analysis subscribes reliably with windows longer
than the run, so its recorded /analysis/* must equal ``filament-lab reprocess`` of the same bag
(tests/bags/test_live_reference.py checks this without starting any node). The simulation is
deterministic; the recording is not byte-reproducible (log times are receipt times).
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
BIN = Path(sys.executable).parent
SIM = ["preset:=paper", "n_tracers:=150", "duration:=4.0", "record_every:=0.1", "seed:=0",
       "wait_for_subscribers:=2"]


def _wait_for_recorder(env: dict[str, str], topics: list[str], timeout_s: float = 30) -> None:
    """Until the recorder's subscriptions to ``topics`` are in the graph (plus a second for the
    publishers to match them): otherwise the first frames' analysis could go unrecorded."""
    import rclpy

    os.environ.update(ROS_DOMAIN_ID=env["ROS_DOMAIN_ID"],
                      ROS_AUTOMATIC_DISCOVERY_RANGE=env["ROS_AUTOMATIC_DISCOVERY_RANGE"])
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("record_live_probe", context=context)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and not all(node.count_subscribers(t) for t in topics):
        time.sleep(0.1)
    time.sleep(1.0)
    node.destroy_node()
    context.try_shutdown()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE / "live", help="bag directory")
    parser.add_argument("--force", action="store_true", help="replace an existing bag")
    args = parser.parse_args(argv)
    if args.out.exists() and not args.force:
        print(f"{args.out} exists; pass --force to regenerate", file=sys.stderr)
        return 2
    staging = Path(tempfile.mkdtemp(prefix="filament-lab-live-"))
    env = dict(os.environ, ROS_DOMAIN_ID=str(200 + os.getpid() % 30),
               ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", ROS_HOME=str(staging / "ros"))

    def start(exe: str, params: list[str]) -> subprocess.Popen:
        cmd = [str(BIN / exe), "--ros-args", *[a for p in params for a in ("-p", p)]]
        return subprocess.Popen(cmd, env=env, start_new_session=True)

    recorder = start("recorder", [f"output:={staging / 'live'}", "discovery_period_s:=0.2"])
    analysis = start("analysis_node", ["reliable:=true", "queue_depth:=1000",
                                       "refresh_period_s:=0.3", "window_frames:=100000",
                                       "max_W_windows:=100000"])
    _wait_for_recorder(env, [f"/analysis/{n}" for n in ("mean_cluster_size", "n_clusters",
                                                         "mean_radius_m")])
    sim = start("sim_node", SIM)
    status = sim.wait(timeout=300)
    time.sleep(1.5)
    for proc in (analysis, recorder):
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=30)
    if status != 0:
        print("sim_node failed", file=sys.stderr)
        return 1
    if args.out.exists():
        shutil.rmtree(args.out)
    shutil.move(str(staging / "live"), args.out)
    shutil.rmtree(staging, ignore_errors=True)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
