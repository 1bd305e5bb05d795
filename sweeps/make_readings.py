"""The paper's other readings of W and of the cluster link rule, from the bags of finished runs.

    python sweeps/make_readings.py sweeps/kinematics sweeps/fig3 [--out sweeps/readings]

Each run whose bag is still on this machine (a sweep keeps it beside ``result.json``; it is
never committed) is read once and pushed through one analysis pipeline per reading:

- W closed by the crossing (D of centre-of-mass travel, .tex line 165) and by an interval t*
  (line 947; t* the system's passage value, every run's transits pooled), beside the default
  ℓ_c of travel (lines 250, 937), which the run's own summary has;
- the link rule at 1.0 (strict contact), 1.15 and 2.0 (a gap of one diameter) tracer diameters,
  beside the default 1.2 (line 83: "within a distance of one particle size").

For each it writes ``OUT/SWEEP/RUN/READING.json``: the run's scalars (``RunSummary``), its P(s)
windows and the reading. ``filament-lab figures … --readings OUT`` turns them into the master
curve's exponent under each window of W and Table S2 under each link rule. Finished runs are
skipped unless ``--force``; the files are small and committed.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from filament_lab_analysis.pipeline import Pipeline
from filament_lab_analysis.summary import RunSummary
from filament_lab_bags.reader import BagFrames
from tqdm import tqdm

LINK_FACTORS = (1.0, 1.15, 2.0)


def _pooled_t_star(folders: list[Path]) -> float:
    transits = []
    for folder in folders:
        for summary in folder.glob("*/report/summary.json"):
            transits += json.loads(summary.read_text()).get("passage_times_s") or []
    if not transits:
        raise SystemExit("no run has passage times: reprocess the sweeps first "
                         "(python sweeps/rereport.py …)")
    return float(np.median(transits))


def _slim(pipeline: Pipeline, reading: dict) -> dict:
    summary = pipeline.summary()
    keep = {k: summary[k] for k in ("link_factor", "W_window", "psd", "n_W_windows")}

    return {**RunSummary.from_dict(summary).to_dict(), **keep, "reading": reading}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", type=Path, nargs="+")
    parser.add_argument("--out", type=Path, default=Path("sweeps/readings"))
    parser.add_argument("--force", action="store_true")
    args = parser.parse_args()
    t_star = _pooled_t_star(args.sweeps)
    print(f"t* (passage, pooled over the sweeps' runs) = {t_star:.4g} s")
    runs = [d for folder in args.sweeps for d in sorted(folder.iterdir())
            if (d / "result.json").is_file() and (d / "bag").is_dir()]
    for run in tqdm(runs, unit="run"):
        out = args.out / run.parent.name / run.name
        if (out / "done").is_file() and not args.force:
            continue
        frames = BagFrames(run / "bag")
        pipelines: dict[str, tuple[Pipeline, dict]] = {}
        for frame in frames:
            if not pipelines:
                arena = frames.arena
                pipelines = {
                    "W_crossing": (Pipeline(arena, W_window="crossing", master_curve=None),
                                   {"W_window": "crossing"}),
                    "W_t_star": (Pipeline(arena, W_window=t_star, master_curve=None),
                                 {"W_window": "t*", "W_window_s": t_star}),
                    **{f"link_{f:g}": (Pipeline(arena, link_factor=f, master_curve=None),
                                       {"link_factor": f}) for f in LINK_FACTORS}}
            for pipeline, _ in pipelines.values():
                pipeline.push(frame)
        out.mkdir(parents=True, exist_ok=True)
        for name, (pipeline, reading) in pipelines.items():
            (out / f"{name}.json").write_text(json.dumps(_slim(pipeline, reading)) + "\n")
        (out / "done").write_text("")
    return 0


if __name__ == "__main__":
    sys.exit(main())
