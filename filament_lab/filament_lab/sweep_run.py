"""One run of a sweep, on a worker, so that it can be cut off anywhere and taken up again.

A Brownian-dynamics run is recorded in segments: ``segments/0000``, ``0001``, … are complete bags,
each closed at a checkpoint ``checkpoint-K.npz`` that holds the engine's state after K segments.
A run that is killed (a worker's SIGKILL, a power cut) leaves at most a ``.part`` segment, which
the next attempt deletes before it continues bit-identically from the newest checkpoint that
loads. Nothing is half-kept: the run's ``bag`` is written from the complete segments only when
the run ends, then reprocessed into ``report/``, and ``result.json``, written last and
atomically, is what marks the run finished.

With ``until_plateau`` a run goes on past ``duration``, segment by segment, until ⟨s⟩(t) has
saturated with s_L known to the asked relative error (the analysis pipeline runs on the frames
as they are written), or until ``max_duration``.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_analysis.summary import RunSummary
from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.frames import Frame

RESULT = "result.json"
SPEC = "run.json"

#: The row of ``sweep.csv`` takes these fields of the run's summary (after name and the grid).
SUMMARY_KEYS = RunSummary.TABLE


def spec_key(spec: dict[str, Any]) -> dict[str, Any]:
    """What makes two runs the same run (the row's science), without presentation options."""
    return {k: spec.get(k) for k in ("model", "preset", "overrides", "duration",
                                     "until_plateau")}


def write_json_atomic(path: Path, value: Any) -> None:
    """Write JSON so that a reader sees the old file or the new one, never a torn one."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(value, indent=2) + "\n")
    os.replace(tmp, path)


def finished_row(directory: Path, spec: dict[str, Any]) -> dict[str, Any] | None:
    """The row of a finished run of ``spec`` in ``directory``, or None (absent, torn, other)."""
    try:
        done = json.loads((directory / RESULT).read_text())
        if spec_key(done["spec"]) == spec_key(spec) and isinstance(done["row"], dict):
            return dict(done["row"])
    except (OSError, ValueError, KeyError, TypeError):
        pass
    return None


def run_point(spec: dict[str, Any], run_dir: str) -> dict[str, Any]:
    """Run (or continue, or just return) one sweep run; returns its row of ``sweep.csv``.

    Args:
        spec: ``name``, ``model`` (``bd`` or ``sweeping``), ``preset``, ``overrides``,
            ``duration`` (τ̃, or sweeps for the sweeping model), ``until_plateau`` (None or
            ``max_duration`` τ̃ and ``s_L_rel_err``), ``checkpoint_every`` (τ̃), ``report``.
        run_dir: The run's folder (on a file system the workers and the driver share).

    Raises:
        FilamentLabError: The run failed (its message says why, in one line).
    """
    directory = Path(run_dir)
    row = finished_row(directory, spec)
    if row is not None:
        return row
    directory.mkdir(parents=True, exist_ok=True)
    try:
        earlier = json.loads((directory / SPEC).read_text())
    except (OSError, ValueError):
        earlier = None
    if not isinstance(earlier, dict) or spec_key(earlier.get("spec", {})) != spec_key(spec):
        _clear(directory)  # another run's leftovers (or none): start afresh
        earlier = {"spec": spec, "starts": 0}
    earlier["starts"] = int(earlier.get("starts", 0)) + 1
    before = float(earlier.get("wall_s_total", 0.0))
    write_json_atomic(directory / SPEC, earlier)
    t0 = time.perf_counter()

    def spent() -> None:  # at each checkpoint: what a killed attempt cost is not lost
        write_json_atomic(directory / SPEC, {
            **earlier, "wall_s_total": round(before + time.perf_counter() - t0, 3)})

    if spec["model"] == "sweeping":
        row = _run_sweeping(spec, directory)
    else:
        row = _run_bd(spec, directory, on_checkpoint=spent)
    wall = time.perf_counter() - t0
    row = {**row, "starts": earlier["starts"], "wall_s": round(wall, 3),
           "wall_s_total": round(before + wall, 3)}
    write_json_atomic(directory / RESULT, {"spec": spec, "row": row})
    return row


def _clear(directory: Path) -> None:
    for child in directory.iterdir():
        if child.is_dir() and not child.is_symlink():
            shutil.rmtree(child)
        else:
            child.unlink()


def checkpoints(directory: Path) -> list[tuple[int, Path]]:
    """A run's checkpoints as (segments before it, path), newest first."""
    found = []
    for path in directory.glob("checkpoint-*.npz"):
        number = path.stem.removeprefix("checkpoint-")
        if number.isdigit():
            found.append((int(number), path))
    return sorted(found, reverse=True)


def _resume(directory: Path, params: Any) -> tuple[Any, int] | None:
    """The newest checkpoint that loads, whose parameters are this run's and whose segments
    are all there, as (simulation, segments kept); None to start from scratch."""
    from filament_lab_sim.run import Simulation

    segments = directory / "segments"
    for count, path in checkpoints(directory):
        try:
            sim = Simulation.resume(path)
        except (FilamentLabError, OSError, ValueError, KeyError):
            continue
        if sim.params.to_dict() != params.to_dict():
            continue
        if all((segments / f"{k:04d}").is_dir() for k in range(count)):
            return sim, count
    return None


def _segment_frames(segments: Path, count: int) -> Iterator[Frame]:
    """The frames of the first ``count`` complete segments, in order."""
    from filament_lab_bags.reader import BagFrames

    for k in range(count):
        yield from BagFrames(segments / f"{k:04d}")


class _Tee:
    """A BagWriter stand-in for :func:`record` that also feeds the analysis pipeline."""

    def __init__(self, bag: Any, pipeline: Any) -> None:
        self.bag, self.pipeline = bag, pipeline

    def write_frame(self, stamp_ns: int, *, tracers_m: np.ndarray, beads_m: np.ndarray) -> None:
        self.bag.write_frame(stamp_ns, tracers_m=tracers_m, beads_m=beads_m)
        self.pipeline.push(Frame(stamp_ns=stamp_ns, tracers=tracers_m, beads=beads_m))


def at_plateau(pipeline: Any, rel_err: float) -> bool:
    """Whether ⟨s⟩(t) so far has saturated with s_L known to ``rel_err`` (relative)."""
    from filament_lab_analysis.growth import plateau

    fit = plateau(pipeline.growth())
    return fit is not None and fit.s_L > 0 and fit.s_L_err <= rel_err * fit.s_L


def _run_bd(spec: dict[str, Any], directory: Path, *,
            on_checkpoint: Any = None) -> dict[str, Any]:
    from filament_lab_analysis.pipeline import Pipeline
    from filament_lab_analysis.reprocess import reprocess
    from filament_lab_bags.writer import BagWriter
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import Simulation, record

    params = preset(spec["preset"]).with_updates(spec["overrides"]).validate()
    segments = directory / "segments"
    resumed = _resume(directory, params)
    if resumed is None:
        for _, path in checkpoints(directory):
            path.unlink()
        shutil.rmtree(segments, ignore_errors=True)
        sim, count = Simulation(params), 0
    else:
        sim, count = resumed
    segments.mkdir(exist_ok=True)
    for stale in segments.iterdir():  # a cut-off segment, or segments past the checkpoint
        if not (stale.name.isdigit() and int(stale.name) < count):
            shutil.rmtree(stale) if stale.is_dir() else stale.unlink()
    resumed_from = sim.time
    pipeline = Pipeline(sim.arena())
    for frame in _segment_frames(segments, count):
        pipeline.push(frame)

    duration = float(spec["duration"])
    until = spec.get("until_plateau")
    end = float(until["max_duration"]) if until else duration
    # Segments hold whole numbers of frames, so every segment has a frame and its /arena.
    frame_tau = params.record_every
    every = max(round(float(spec["checkpoint_every"]) / frame_tau), 1) * frame_tau
    eps = 0.5 * params.dt
    steps, wall = 0, 0.0
    while sim.time < end - eps:
        if until and sim.time >= duration - eps and at_plateau(pipeline, until["s_L_rel_err"]):
            break
        left = (duration if sim.time < duration - eps else end) - sim.time
        chunk = left if left < every + frame_tau - eps else every
        part = segments / f"{count:04d}.part"
        with BagWriter(part, arena=sim.arena()) as bag:
            timing = record(sim, _Tee(bag, pipeline), duration=chunk,  # type: ignore[arg-type]
                            write_first=count == 0)
        steps, wall = steps + int(timing["steps"]), wall + timing["wall_s"]
        part.rename(segments / f"{count:04d}")
        count += 1
        tmp = directory / f".checkpoint-{count:04d}.tmp.npz"
        sim.checkpoint(tmp)
        os.replace(tmp, directory / f"checkpoint-{count:04d}.npz")
        for number, old in checkpoints(directory):
            if number < count:
                old.unlink()
        if on_checkpoint is not None:
            on_checkpoint()

    bag_dir = directory / "bag"
    staging = directory / "bag.part"
    shutil.rmtree(staging, ignore_errors=True)
    with BagWriter(staging, arena=sim.arena()) as bag:
        for frame in _segment_frames(segments, count):
            bag.write_frame(frame.stamp_ns, tracers_m=frame.tracers, beads_m=frame.beads)
    shutil.rmtree(bag_dir, ignore_errors=True)
    staging.rename(bag_dir)
    summary = reprocess(bag_dir, directory / "report", force=True, progress=False,
                        report=bool(spec.get("report")), warn=False)
    thin_timeseries(directory / "report")
    shutil.rmtree(segments)
    return {**RunSummary.from_dict(summary).row(),
            "duration_tau": round(sim.time, 6), "resumed_from_tau": round(resumed_from, 6),
            "steps_per_s": round(steps / wall, 1) if wall > 0 else None}


#: Rows of ``timeseries_thin.csv``: what a committed sweep keeps of a run's time series.
THIN_ROWS = 1000


def thin_timeseries(report: Path, *, rows: int = THIN_ROWS) -> Path:
    """Write ``report/timeseries_thin.csv``: at most ``rows`` rows of ``timeseries.csv``, small
    enough to commit. Three fifths are every k-th row (the last one always), fine enough for
    ⟨r⟩(t) and the growth fit; two fifths are spaced geometrically in the frame index, so the
    run's start keeps every frame: what an early forecast of s_L sees live."""
    lines = (report / "timeseries.csv").read_text().splitlines()
    header, body = lines[0], lines[1:]
    early = (2 * rows) // 5
    step = max(-(-len(body) // max(rows - early, 1)), 1)
    index = set(range(0, len(body), step))
    if body:
        index.add(len(body) - 1)
        index.update(int(i) - 1 for i in np.geomspace(1, len(body), max(early, 1)))
    kept = [body[i] for i in sorted(index)]
    out = report / "timeseries_thin.csv"
    out.write_text("\n".join([header, *kept]) + "\n")
    return out


def _run_sweeping(spec: dict[str, Any], directory: Path) -> dict[str, Any]:
    """The sweeping model (seconds, not hours: no checkpoints); ⟨s⟩ per sweep is fitted as
    the simulator's ⟨s⟩(t) is, on the model's own periodic cluster count. Its record is in
    cells and sweeps (D = L, W = 2w + 1, ℓ_c = L − 1); one sweep crosses the box once, so it
    is the model's t* and τ/t* = 1/k_eff in sweeps."""
    from filament_lab_analysis.growth import fit_growth, plateau
    from filament_lab_sim.sweeping import run_sweeping

    p = {"L": 100, "n_tracers": 800, "w": 5, "seed": 0, **spec["overrides"]}
    n_sweeps = int(spec["duration"])
    t0 = time.perf_counter()
    result = run_sweeping(L=p["L"], n_tracers=p["n_tracers"], w=p["w"], n_sweeps=n_sweeps,
                          seed=p["seed"])
    wall = time.perf_counter() - t0
    if result.halted_at is not None:
        raise FilamentLabError(f"no free site left along the sweep direction at sweep "
                               f"{result.halted_at + 1} (too many tracers for L and w)")
    sweeps = np.arange(len(result.mean_cluster_size), dtype=np.float64)
    with (directory / "timeseries.csv").open("w") as stream:
        stream.write("sweep,mean_cluster_size,n_clusters\n")
        for k, (mean, n) in enumerate(zip(result.mean_cluster_size, result.n_clusters)):
            stream.write(f"{k},{mean:.9g},{int(n)}\n")
    fit = fit_growth(sweeps, result.mean_cluster_size)
    sat = plateau(fit)
    width = 2 * p["w"] + 1
    record = RunSummary(
        system="toy", n_frames=len(sweeps), duration_s=float(n_sweeps),
        n_tracers=p["n_tracers"], n_beads=p["L"], arena_diameter_m=float(p["L"]),
        lc_m=float(p["L"] - 1), saturated=sat is not None,
        s_L=sat.s_L if sat else None, s_L_err=sat.s_L_err if sat else None,
        s_norm_L=sat.s_L / p["n_tracers"] if sat else None,
        k_eff=sat.k_eff if sat else None, k_eff_err=sat.k_eff_err if sat else None,
        tau_s=1.0 / sat.k_eff if sat else None, t_star=1.0, t_star_reading="one sweep",
        tau_over_t_star=1.0 / sat.k_eff if sat else None,
        W_m=float(width), W_over_D=width / p["L"])
    return {**record.row(), "W_cells": width,
            "mean_size_last": float(result.mean_cluster_size[-1]),
            "sweeps_per_s": round(n_sweeps / wall, 1) if wall > 0 else None}
