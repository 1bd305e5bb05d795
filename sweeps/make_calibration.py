"""Write filament_lab/filament_lab/data/calibration.csv from the calibration sweep.

    filament-lab sweep sweeps/calibration.yaml      # (resumes; finished runs are committed)
    python sweeps/make_calibration.py
"""

import csv
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "filament_lab"))  # the source tree's, not an installed copy
from filament_lab.calibration import COLUMNS, TABLE, table_rows  # noqa: E402


def main() -> int:
    rows = table_rows(HERE / "calibration" / "sweep.csv")
    if not rows:
        print("no finished calibration runs in sweeps/calibration/sweep.csv", file=sys.stderr)
        return 1
    TABLE.parent.mkdir(exist_ok=True)
    with TABLE.open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(f"{len(rows)} rows -> {TABLE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
