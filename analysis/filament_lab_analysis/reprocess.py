"""Offline reprocessing: a contract bag in, timeseries.csv, summary.json and the report out.

The bag streams through :class:`filament_lab_bags.reader.BagFrames` into the same :class:`Pipeline`
the
online node uses. Output is written to a temporary sibling directory and renamed at the end, so
a failure never leaves a half-written ``--out`` and an existing one is untouched without
``force``.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import ContractError
from filament_lab_bags.frames import Frame
from filament_lab_bags.reader import BagFrames
from filament_lab_bags.writer import prepare_output, refuse_existing
from tqdm import tqdm

from .clusters import DEFAULT_LINK_FACTOR
from .forecast import MasterCurve
from .pipeline import TIMESERIES_COLUMNS, Pipeline

#: A bag whose positions all stay within this fraction of /arena's radius is warned about.
FITS_ARENA = 0.25
_NAN = re.compile(r"(?<![\w.])-?nan(?![\w.])")


def reprocess(
    bag: Path | str,
    out: Path | str,
    *,
    force: bool = False,
    link_factor: float = DEFAULT_LINK_FACTOR,
    progress: bool = True,
    report: bool = True,
    warn: bool = True,
    master_curve: MasterCurve | None | bool = True,
    W_window: str | float = "contour",
) -> dict[str, Any]:
    """Compute every metric of a bag and write them to ``out``.

    Args:
        bag: rosbag2 MCAP directory or ``.mcap`` file following the topic contract.
        out: Output directory (created; must not exist unless ``force``).
        force: Replace an existing ``out``.
        link_factor: Cluster link rule in tracer diameters.
        progress: Show a progress bar on stderr when reading takes more than two seconds.
        report: Also draw the figures and report.html.
        warn: Print the warnings on stderr (they are in summary.json's ``warnings`` either
            way).
        master_curve: The master curve for the forecast of s_L; True: the packaged one (the
            committed sweep); None: the forecast from the ⟨s⟩(t) series alone.
        W_window: What closes a sweep-width window: ``contour`` (ℓ_c of centre-of-mass travel,
            the default), ``crossing`` (D of travel) or a time in seconds
            (:class:`~filament_lab_analysis.pipeline.Pipeline`).

    Returns:
        The summary written to ``summary.json``.

    Raises:
        BagError: The bag is missing or unreadable.
        ContractError: The bag breaks the topic contract.
        OutputExistsError: ``out`` exists and ``force`` is false, or is (or holds) ``bag``.
    """
    out = Path(out)
    frames = BagFrames(bag)
    keep = (Path(bag),)  # --force never eats the bag
    refuse_existing(out, force=force, keep=keep, kind="folder", marker="summary.json")
    bar = tqdm(total=frames.total_bytes, unit="B", unit_scale=True, delay=2.0, leave=False,
               disable=not progress, desc="reprocess", file=sys.stderr)
    frames.on_bytes = bar.update
    curve = MasterCurve.load() if master_curve is True else master_curve or None
    pipeline: Pipeline | None = None
    seen = _Seen()
    try:
        for frame in frames:
            if pipeline is None:
                assert frames.arena is not None  # frames come only once /arena has
                pipeline = Pipeline(frames.arena, link_factor=link_factor,
                                    master_curve=curve, W_window=W_window)
            pipeline.push(frame)
            seen.push(frame)
    finally:
        bar.close()
    if pipeline is None:
        raise ContractError(f"{Path(bag).name}: no complete /chain + /tracers frame in the bag")
    summary = pipeline.summary()
    warnings = [w for w in (frames.warning,) if w]
    if frames.foreign_frame_ids:
        warnings.append(f"messages in frame(s) {sorted(frames.foreign_frame_ids)}, not 'arena'")
    if summary["t_star_reading"] == "ballistic" and summary["t_star"] is not None \
            and summary["system"] != "toy":
        warnings.append(f"the centre of mass crossed the arena {summary['n_passages']} time(s), "
                        "fewer than the two the paper's t* (one passage) needs: t* is D over "
                        "its ballistic speed instead (t_star_reading)")
    if summary["t_star_reading"] == "ballistic" and summary["t_star"] is not None \
            and not summary["t_star_resolved"] \
            and summary["system"] != "toy":  # the sweeping model's band jumps: no ballistics
        step = summary["duration_s"] / max(summary["n_frames"] - 1, 1)
        warnings.append(f"frames every {step:.3g} s do not resolve the filament's ballistic "
                        "motion: t* is biased high (record at least three times as often)")
    warnings += frames.pairing_warnings() + seen.against(pipeline.arena)
    warnings += _report_warnings(summary)
    summary.update(bag=str(bag), arena=pipeline.arena.to_dict(), warnings=warnings)
    for text in warnings if warn else ():
        print(f"filament-lab reprocess: warning: {text}", file=sys.stderr)

    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    staging.chmod(0o777 & ~umask)  # mkdtemp's 0700 would become the output folder's mode
    try:
        ts = pipeline.timeseries()
        write_timeseries(staging / "timeseries.csv", ts)
        (staging / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        if report:
            from .report import write_report

            write_report(staging, ts, summary, pipeline.details())
        prepare_output(out, force=force, keep=keep, kind="folder", marker="summary.json")
        staging.rename(out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return summary


def write_timeseries(path: Path, ts: dict[str, np.ndarray]) -> None:
    """Write the per-frame columns as CSV (header row; empty field for an undefined value)."""
    table = np.column_stack([ts[name] for name in TIMESERIES_COLUMNS])
    text = io.StringIO()
    np.savetxt(text, table, fmt="%.9g", delimiter=",", header=",".join(TIMESERIES_COLUMNS),
               comments="")
    path.write_text(_NAN.sub("", text.getvalue()))


class _Seen:
    """What the frames hold, set against what /arena declares: a bag whose /arena describes
    another experiment (or another unit) is analysed all the same, with a warning."""

    def __init__(self) -> None:
        self.tracers = [math.inf, 0]  # fewest and most per frame
        self.bead_counts: set[int] = set()
        self.farthest_m = 0.0
        self.unplaced = 0  # positions that are not finite numbers
        self.last_stamp_ns: int | None = None
        self.not_after = 0  # frames stamped at or before the frame before them

    def push(self, frame: Frame) -> None:
        if self.last_stamp_ns is not None and frame.stamp_ns <= self.last_stamp_ns:
            self.not_after += 1
        self.last_stamp_ns = frame.stamp_ns
        n = len(frame.tracers)
        self.tracers = [min(self.tracers[0], n), max(self.tracers[1], n)]
        self.bead_counts.add(len(frame.beads))
        xy = np.concatenate([frame.tracers, frame.beads])
        finite = np.isfinite(xy).all(axis=1)
        self.unplaced += int((~finite).sum())
        if finite.any():
            self.farthest_m = max(self.farthest_m, float(np.hypot(*xy[finite].T).max()))

    def against(self, arena: Arena) -> list[str]:
        """One warning per disagreement."""
        out = []
        low, high = self.tracers
        if arena.n_tracers and (high < arena.n_tracers / 2 or low > arena.n_tracers):
            out.append(f"/arena declares n_tracers {arena.n_tracers}, but the frames hold "
                       f"{low:.0f} to {high} tracers")
        if arena.n_beads not in self.bead_counts:
            counts = sorted(self.bead_counts)
            out.append(f"/arena declares n_beads {arena.n_beads}, but /chain holds "
                       f"{', '.join(map(str, counts[:3]))}{' …' if len(counts) > 3 else ''} "
                       "poses a frame")
        reach = arena.arena_radius_m + max(arena.tracer_diameter_m, arena.bead_diameter_m)
        if arena.system == "toy":  # the sweeping model's square box of side D: its corners
            reach *= math.sqrt(2)
        if self.farthest_m > 1.1 * reach:
            out.append(f"positions lie up to {self.farthest_m:.3g} m from the arena's centre, "
                       f"past its radius {arena.arena_radius_m:.3g} m (another unit, or "
                       "another origin than the arena's centre?)")
        if 0 < self.farthest_m < FITS_ARENA * arena.arena_radius_m:
            out.append(f"every position lies within {self.farthest_m:.3g} m of the arena's "
                       f"centre, {self.farthest_m / arena.arena_radius_m:.2g} of its radius "
                       f"{arena.arena_radius_m:.3g} m: /arena does not fit the frames (another "
                       "unit?), and t*, W/D and ⟨r⟩/R rest on its diameter")
        if self.unplaced:
            out.append(f"{self.unplaced} positions are not finite numbers (left out)")
        if self.not_after:
            out.append(f"{self.not_after} frames are stamped at or before the frame before "
                       "them (a bag not in time order, or frames recorded twice): t and the "
                       "fits in time are not to be trusted")
        return out



def _report_warnings(summary: dict[str, Any]) -> list[str]:
    """What the summary leaves open, as warnings: a null s_L and why (with the level reached,
    the honest lower bound, beside the unsaturated fit's extrapolation), and the forecast's own
    warnings while s_L is unknown. Every warning printed is also in ``summary.json``."""
    out = [f"{name} is null: {summary['left_out'][name]}" for name in ("ℓ_p", "W")
           if name in summary["left_out"]]
    growth = summary["growth"]
    if summary["n_tracers"] and not growth["saturated"]:
        text = f"s_L is null: {growth['reason']}"
        if growth.get("s_L") is not None and summary.get("s_L_observed") is not None:
            text += (f" (the level reached, ⟨s⟩ − 1 over the last tenth, is "
                     f"{summary['s_L_observed']:.3g}; the unsaturated fit's "
                     f"{growth['s_L']:.3g} is an extrapolation, not a bound)")
        out.append(text)
    forecast = summary["forecast"]
    if not summary["saturated"] and forecast["s_L"] is not None:
        out += [f"forecast: {text}" for text in forecast["warnings"]]
    return out
