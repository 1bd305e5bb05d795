"""Package the committed master curve for the live forecast of s_L.

    filament-lab figures sweeps/sweeping sweeps/calibration sweeps/fig3 --out sweeps/figures --force
    python sweeps/make_master_curve.py

copies sweeps/figures/master_curve.json (the curve ⟨s⟩_L(W/D) fitted on the saturated runs)
to analysis/filament_lab_analysis/data/master_curve.json, which analysis_node and reprocess read.
"""

import json
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).parent
SOURCE = HERE / "figures" / "master_curve.json"
TARGET = HERE.parent / "analysis" / "filament_lab_analysis" / "data" / "master_curve.json"


def main() -> int:
    if not SOURCE.is_file():
        print(f"{SOURCE}: missing; run `filament-lab figures … --out sweeps/figures` first",
              file=sys.stderr)
        return 1
    curve = json.loads(SOURCE.read_text(encoding="utf-8"))
    TARGET.parent.mkdir(exist_ok=True)
    shutil.copyfile(SOURCE, TARGET)
    print(f"⟨s̃⟩_L = s_L / N_t = {curve['prefactor']:.4g} (W/D)^{curve['exponent']:.3g} from "
          f"{curve['n_runs']} runs -> {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
