"""`reprocess` end to end on a 5 000-frame, 600-tracer bag against rosbags + scipy.

The baseline is what one writes without the fast paths: rosbags' AnyReader and deserialiser
(one Python object per pose), scipy's cKDTree + connected_components per frame. It is timed on
the first 500 frames of the same bag in the same run. Target: ≥ 5 000 frames/s.
"""

from __future__ import annotations

import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from filament_lab_analysis.reprocess import reprocess
from filament_lab_bags.contract import Arena
from filament_lab_bags.writer import BagWriter
from rosbags.highlevel import AnyReader
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

FRAMES, TRACERS, BEADS, BASELINE_FRAMES = 5000, 600, 37, 500


def make_bag(path: Path, frames: int = FRAMES) -> None:
    rng = np.random.default_rng(0)
    arena = Arena(system="sim", arena_diameter_m=0.5, tracer_diameter_m=0.005,
                  n_tracers=TRACERS, bead_diameter_m=0.01, n_beads=BEADS,
                  contour_length_m=0.36)
    tracers = rng.uniform(-0.17, 0.17, (TRACERS, 2))
    angles = np.cumsum(rng.normal(0, 0.2, BEADS - 1))
    chain = np.vstack([[0, 0], np.cumsum(0.01 * np.column_stack([np.cos(angles),
                                                                  np.sin(angles)]), 0)])
    with BagWriter(path, arena=arena, compress=False) as bag:
        for k in range(frames):
            tracers += rng.normal(0, 1e-4, tracers.shape)
            bag.write_frame(k * 10**8, tracers_m=tracers, beads_m=chain + 1e-3 * k % 0.2)


def baseline(path: Path) -> float:
    start = time.perf_counter()
    frames = 0
    with AnyReader([path]) as reader:
        conns = [c for c in reader.connections if c.topic == "/tracers"]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            xy = np.array([(p.position.x, p.position.y) for p in msg.poses])
            pairs = cKDTree(xy).query_pairs(0.006, output_type="ndarray")
            graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                               shape=(len(xy), len(xy)))
            connected_components(graph, directed=False)
            frames += 1
            if frames == BASELINE_FRAMES:
                break
    return frames / (time.perf_counter() - start)


def profile(bag: Path, out: Path, top: int = 8) -> list[tuple[str, float]]:
    """Own time per frame (µs) of the costliest functions of one reprocess, by module."""
    import cProfile
    import pstats

    profiler = cProfile.Profile()
    profiler.enable()
    reprocess(bag, out, progress=False, report=False)
    profiler.disable()
    stats = pstats.Stats(profiler).stats  # type: ignore[attr-defined]
    by_place: dict[str, float] = {}
    for (filename, _, name), (_, _, own, _, _) in stats.items():
        parts = Path(filename).parts
        module = "/".join(parts[-2:]) if len(parts) > 1 else filename
        key = f"{module}:{name}"
        by_place[key] = by_place.get(key, 0.0) + own
    frames = FRAMES // 5
    ranked = sorted(by_place.items(), key=lambda kv: -kv[1])[:top]
    return [(where, 1e6 * own / frames) for where, own in ranked]


def peak_rss_mb(bag: Path, out: Path) -> float:
    """Peak resident memory of `filament-lab reprocess` on ``bag`` in a fresh process (MB)."""
    cli = Path(sys.executable).with_name("filament-lab")
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    subprocess.run([str(cli), "reprocess", str(bag), "--out", str(out), "--quiet",
                    "--no-report"], check=True)
    return max(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, before) / 1024


def main() -> int:
    work = Path(tempfile.mkdtemp(prefix="bench-reprocess-"))
    try:
        bag = work / "bag"
        print(f"writing a {FRAMES}-frame, {TRACERS}-tracer bag …", flush=True)
        make_bag(bag)
        short = work / "short"
        make_bag(short, frames=FRAMES // 5)
        rss_short = peak_rss_mb(short, work / "rss_short")
        rss_long = peak_rss_mb(bag, work / "rss_long")
        size = sum(f.stat().st_size for f in bag.iterdir()) / 1e6
        reprocess(bag, work / "warm", progress=False, report=False)  # JIT caches
        start = time.perf_counter()
        reprocess(bag, work / "out", progress=False, report=False)
        ours = FRAMES / (time.perf_counter() - start)
        start = time.perf_counter()
        reprocess(bag, work / "out_report", progress=False, report=True)
        with_report = FRAMES / (time.perf_counter() - start)
        base = baseline(bag)
        breakdown = profile(short, work / "profiled")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"bag: {size:.0f} MB")
    print(f"filament-lab reprocess (no figures): {ours:8.0f} frames/s")
    print(f"filament-lab reprocess (with report): {with_report:8.0f} frames/s")
    print(f"rosbags + scipy baseline:            {base:8.0f} frames/s")
    print(f"ratio: {ours / base:.1f}x (target >= 5000 frames/s)")
    print(f"peak memory: {rss_short:.0f} MB for {FRAMES // 5} frames, {rss_long:.0f} MB for "
          f"{FRAMES} frames (streaming: flat in bag length)")
    print(f"where the time goes ({FRAMES // 5} frames under cProfile, which slows Python calls; "
          "own time per frame):")
    for where, us in breakdown:
        print(f"  {us:6.1f} µs  {where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
