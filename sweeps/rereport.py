"""Reprocess the finished runs of a sweep whose bags are still on this machine, with the
analysis as it is now, so that their committed summaries carry every field of it.

    python sweeps/rereport.py sweeps/fig3 [sweeps/kinematics …] [--force]

A run is taken when it has its ``result.json`` (it finished) and its ``bag/`` (kept on the
machine that ran it, never committed). Its ``report/summary.json`` and
``report/timeseries_thin.csv`` are rewritten and the row in ``result.json`` updated; the
simulation is not rerun. Runs whose summary is already current are skipped unless
``--force``. Run ``filament-lab sweep CONFIG`` afterwards (with no run left, it only rewrites
``sweep.csv``) when the sweep is not running.
"""

import json
import sys
from pathlib import Path

from filament_lab.sweep_run import RESULT, thin_timeseries, write_json_atomic
from filament_lab_analysis.reprocess import reprocess
from filament_lab_analysis.summary import RunSummary
from tqdm import tqdm


def _current(run: Path) -> bool:
    """Whether the run's summary is already the analysis's present one (it keeps the passage
    times, which older summaries lack)."""
    try:
        return "passage_times_s" in json.loads((run / "report" / "summary.json").read_text())
    except (OSError, ValueError):
        return False


def main(folders: list[str]) -> int:
    force = "--force" in folders
    folders = [f for f in folders if f != "--force"]
    if not folders:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    for folder in map(Path, folders):
        if not (folder / "sweep.json").is_file():
            print(f"{folder}: not a sweep folder (no sweep.json)", file=sys.stderr)
            return 1
        runs = sorted(d for d in folder.iterdir()
                      if (d / RESULT).is_file() and (d / "bag").is_dir()
                      and (force or not _current(d)))
        for run in tqdm(runs, desc=folder.name, unit="run"):
            summary = reprocess(run / "bag", run / "report", force=True, progress=False,
                                report=False, warn=False)
            thin_timeseries(run / "report")
            done = json.loads((run / RESULT).read_text())
            done["row"] = {**done["row"], **RunSummary.from_dict(summary).row()}
            write_json_atomic(run / RESULT, done)
        print(f"{folder}: {len(runs)} runs reprocessed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
