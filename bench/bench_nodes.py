"""analysis_node live: latency per frame at N_t = 600 and the highest rate sustained undropped.

Frames of the paper's system (N = 37, N_t = 600, from the simulator, cycled) are published
from this process as CDR bytes; analysis_node runs as its own process, as at the arena.

1. Latency: frames at ``--latency-hz`` (50 by default). End to end, latency is the wall time
   from publishing a frame's /tracers (the message that completes it) to receiving its
   /analysis/mean_cluster_size back here: two DDS hops plus the analysis. The baseline in the
   same run is a relay process that only passes /tracers back (``raw`` in, ``raw`` out): the
   transport alone. Printed: median and p99 of both, their ratio, and the node's own
   measurement (receipt to results published, from /analysis/summary). Targets: median
   ≤ 2 ms, p99 ≤ 10 ms.
2. Rate: bursts of ``--frames`` frames at increasing rates with the node's default
   sensor-data QoS; a rate is sustained when every frame's result comes back. Printed: the
   highest sustained rate and the first that drops, as a ratio to the latency run's 50 Hz.

    .venv/bin/python bench/bench_nodes.py
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from common import ros_env, start_node, stop_nodes

RELAY = """
import rclpy
from geometry_msgs.msg import PoseArray
from std_msgs.msg import Float64
from rclpy.qos import QoSProfile, ReliabilityPolicy
rclpy.init()
node = rclpy.create_node("relay")
q = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(PoseArray, "/relay", q)
node.create_subscription(PoseArray, "/tracers", lambda d: pub.publish(d), q, raw=True)
try:
    rclpy.spin(node)
except BaseException:
    pass
"""


def frames(n_frames: int) -> tuple[str, list[tuple[np.ndarray, np.ndarray]]]:
    """The paper's system after a short run: /arena JSON and (beads, tracers) in metres."""
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import Simulation

    sim = Simulation(preset("paper"))
    out = []
    for _ in range(n_frames):
        sim.run(2000)
        out.append((sim.beads * 1e-3, sim.tracers * 1e-3))
    return sim.arena().to_json(), out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--latency-frames", type=int, default=1500)
    parser.add_argument("--latency-hz", type=float, default=50.0)
    parser.add_argument("--frames", type=int, default=1000, help="frames per rate burst")
    parser.add_argument("--rates", default="100,200,400,800,1600,3200")
    args = parser.parse_args()

    import rclpy
    from filament_lab_bags import cdr
    from filament_lab_bags.writer import chain_yaw
    from geometry_msgs.msg import PoseArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64, String

    arena_json, pool = frames(100)
    tmp = Path(tempfile.mkdtemp(prefix="filament-lab-bench-"))
    env = ros_env(216, tmp)
    analysis = start_node(["analysis_node"], env=env, params=("marker_period_s:=0.0",))
    relay = start_node([sys.executable, "-c", RELAY], env=env)
    rclpy.init()
    node = rclpy.create_node("bench")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pub_chain = node.create_publisher(PoseArray, "/chain", reliable)
    pub_tracers = node.create_publisher(PoseArray, "/tracers", reliable)
    pub_arena = node.create_publisher(String, "/arena", QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
        reliability=ReliabilityPolicy.RELIABLE))
    back: list[float] = []
    relayed: dict[int, float] = {}
    node.create_subscription(Float64, "/analysis/mean_cluster_size",
                             lambda _m: back.append(time.perf_counter()), reliable)
    summaries: list[str] = []
    node.create_subscription(String, "/analysis/summary", lambda m: summaries.append(m.data), 10)
    node.create_subscription(  # paired by the header stamp inside the relayed bytes
        PoseArray, "/relay",
        lambda d: relayed.setdefault(cdr.pose_array_xy(d)[0], time.perf_counter()), reliable,
        raw=True)

    def spin_for(seconds: float) -> None:
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            executor.spin_once(timeout_sec=0.001)

    print(f"frames: N = {len(pool[0][0])}, N_t = {len(pool[0][1])}")
    pub_arena.publish(String(data=arena_json))
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (pub_tracers.get_subscription_count() < 2
                                           or not node.count_publishers(
                                               "/analysis/mean_cluster_size")):
        spin_for(0.05)
    spin_for(1.0)
    stamp = [0]

    sent: dict[int, float] = {}

    def publish(k: int) -> float:
        beads, tracers = pool[k % len(pool)]
        stamp[0] += 10_000_000
        pub_chain.publish(cdr.serialize_pose_array(stamp[0], beads, chain_yaw(beads)))
        data = cdr.serialize_pose_array(stamp[0], tracers)
        t = time.perf_counter()
        pub_tracers.publish(data)
        sent[stamp[0]] = t
        return t

    def burst(n: int, hz: float) -> tuple[list[float], int]:
        start = len(back)
        times, t0 = [], time.perf_counter()
        for k in range(n):
            due = t0 + k / hz
            while time.perf_counter() < due:
                executor.spin_once(timeout_sec=max(0.0, min(0.0005, due - time.perf_counter())))
            times.append(publish(k))
        spin_for(2.0)
        return times, start

    try:
        times, start = burst(args.latency_frames, args.latency_hz)
        got = back[start:]
        # /analysis/mean_cluster_size carries no stamp: its results pair with the frames by
        # order, which is only right when none was lost. The relay's pair by stamp.
        if len(got) != len(times):
            print(f"the latency run lost {len(times) - len(got)} of {len(times)} results: "
                  "results cannot be paired with their frames; no latency reported")
            return 1
        warm = 50
        lat = (np.array(got) - np.array(times))[warm:] * 1e3
        base = np.array([relayed[k] - t for k, t in sent.items() if k in relayed])[warm:] * 1e3
        print(f"latency over {len(lat)} frames at {args.latency_hz:g} Hz "
              f"({len(got)}/{len(times)} results back):")
        print(f"  analysis_node  median {np.median(lat):6.2f} ms   "
              f"p99 {np.percentile(lat, 99):6.2f} ms")
        print(f"  relay only     median {np.median(base):6.2f} ms   "
              f"p99 {np.percentile(base, 99):6.2f} ms")
        print(f"  ratio          median {np.median(lat) / np.median(base):6.2f}×   "
              f"p99 {np.percentile(lat, 99) / np.percentile(base, 99):6.2f}×")
        import json

        inside = json.loads(summaries[-1])["processing_ms"]
        print(f"  inside the node (receipt → results published, its own clock): median "
              f"{inside['median']:.3f} ms   p99 {inside['p99']:.3f} ms over "
              f"{inside['frames']} frames")
        best, first_drop = None, None
        for hz in [float(r) for r in args.rates.split(",")]:
            times, start = burst(args.frames, hz)
            got = len(back) - start
            rate = len(times) / (times[-1] - times[0])
            print(f"  {hz:6.0f} Hz asked, {rate:6.0f} Hz sent: {got}/{len(times)} results")
            if got == len(times):
                best = rate
            elif first_drop is None:
                first_drop = rate
        if best is None:
            print("every rate tried dropped frames")
        else:
            print(f"highest rate sustained with nothing dropped: {best:.0f} frames/s "
                  f"({best / args.latency_hz:.0f}× the {args.latency_hz:g} Hz of the latency "
                  "run)" + (f"; drops from {first_drop:.0f} frames/s" if first_drop else ""))
    finally:
        stop_nodes([analysis, relay])
        node.destroy_node()
        rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
