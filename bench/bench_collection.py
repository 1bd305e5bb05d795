"""The paper-length collection run: ⟨s⟩(t) at the paper preset, fitted, against the paper.

Runs exactly what a user runs, `filament-lab sim --preset paper` and `filament-lab reprocess`, for
each κ asked for, and prints the fitted ⟨s⟩_L, τ = 1/k_eff, t*, τ/t* and the plateau against the
paper's τ/t* ≈ 35 and t* ≈ 70 τ̃ (Methods; the fit of its Eq. 1). At κ = 1 the filament crosses
the arena in about 230 τ̃, so reaching the plateau takes about 10 000 τ̃; the default 20 000 τ̃
is 200 M steps, about 20 minutes on one core here. Not part of ``make bench`` for that reason:
``make bench-collection``.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

BIN = Path(sys.executable).parent
PAPER_TAU_OVER_T_STAR = 35.0
PAPER_T_STAR = 70.0  # τ̃


def collect(kappa: float, duration: float, seed: int, work: Path) -> dict[str, float | None]:
    """One run at the paper preset with this κ, reprocessed; the summary plus the plateau."""
    bag, out = work / f"k{kappa:g}", work / f"k{kappa:g}_out"
    start = time.perf_counter()
    subprocess.run([str(BIN / "filament-lab"), "sim", "--preset", "paper", "--set",
                    f"kappa={kappa}", "--set", f"seed={seed}", "--set", "record_every=10",
                    "--duration", str(duration), "--out", str(bag), "--quiet"], check=True)
    wall = time.perf_counter() - start
    subprocess.run([str(BIN / "filament-lab"), "reprocess", str(bag), "--out", str(out),
                    "--quiet"], check=True)
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    s = np.array([float(r["mean_cluster_size"]) for r in rows])
    # time_unit_s = 1 in the paper preset: seconds in the bag are τ̃.
    k_eff = summary["k_eff"]
    return {"wall_s": wall, "s_L": summary["s_L"], "s_L_err": summary["s_L_err"],
            "tau": 1.0 / k_eff if k_eff else None, "t_star": summary["t_star"],
            "tau_over_t_star": summary["tau_over_t_star"], "lp_over_lc": summary["lp_over_lc"],
            "first_s": float(s[0]), "plateau_s": float(s[3 * len(s) // 4:].mean()),
            "half_s": float(s[len(s) // 2:3 * len(s) // 4].mean())}


def _f(value: float | None, fmt: str) -> str:
    return "null" if value is None else format(value, fmt)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kappa", type=float, action="append",
                        help="bending stiffness κ (kT), repeatable (default: the preset's 1)")
    parser.add_argument("--duration", type=float, default=20_000.0,
                        help="simulated time per run, τ̃ (default 20 000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--keep", type=Path,
                        help="keep the bags and the reprocess reports (plots) in this directory")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        work = args.keep or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        for kappa in args.kappa or [1.0]:
            try:
                r = collect(kappa, args.duration, args.seed, work)
            except subprocess.CalledProcessError as err:
                print(f"bench_collection: {err.cmd[1]} failed (exit {err.returncode})",
                      file=sys.stderr)
                return 1
            print(f"κ = {kappa:g}, {args.duration:g} τ̃ in {r['wall_s']:.0f} s: "
                  f"⟨s⟩ {r['first_s']:.2f} → {r['half_s']:.2f} (third quarter) → "
                  f"{r['plateau_s']:.2f} (last quarter); fit s_L = ⟨s⟩_L − 1 = "
                  f"{_f(r['s_L'], '.2f')} ± "
                  f"{_f(r['s_L_err'], '.2f')}, τ = {_f(r['tau'], '.0f')} τ̃, "
                  f"t* = {_f(r['t_star'], '.0f')} τ̃ (paper ≈ {PAPER_T_STAR:.0f}), "
                  f"τ/t* = {_f(r['tau_over_t_star'], '.1f')} (paper ≈ "
                  f"{PAPER_TAU_OVER_T_STAR:.0f}), ℓ_p/ℓ_c = {_f(r['lp_over_lc'], '.3f')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
