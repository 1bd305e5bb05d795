"""The paper-length collection run: ⟨s⟩(t) at the paper preset, fitted, against the paper.

Runs exactly what a user runs, `filament-lab sim --preset paper` and `filament-lab reprocess`, for
each κ asked for, and prints the fitted ⟨s⟩_L, τ = 1/k_eff, t* (ballistic, which frames every
2 τ̃ resolve: bench_tstar.py), τ/t*, ℓ_p/ℓ_c and W/D against the paper's τ/t* ≈ 35 and
t* ≈ 70 τ̃ (Methods; the fit of its Eq. 1), and ⟨s⟩ along the way: at 500, 2 500 and 5 000 τ̃
(the mean of the frames within 100 τ̃ of each), over 10 000–12 000 τ̃, and the range of the
800 τ̃ window means after that. At κ = 1 the filament crosses the arena in about 200 τ̃, so
reaching the plateau takes about 10 000 τ̃; the default 20 000 τ̃ is 200 M steps, about 20
minutes on one core here. Not part of ``make bench`` for that reason: ``make
bench-collection``. ``--json FILE`` also writes every printed number (the README's come from
``bench/results/bench_collection.json``).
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


def _mean(t: np.ndarray, s: np.ndarray, low: float, high: float) -> float | None:
    keep = (t >= low) & (t <= high)
    return float(s[keep].mean()) if keep.any() else None


def collect(kappa: float, duration: float, seed: int, work: Path,
            record_every: float) -> dict[str, float | None]:
    """One run at the paper preset with this κ, reprocessed; the summary plus ⟨s⟩ along it."""
    bag, out = work / f"k{kappa:g}", work / f"k{kappa:g}_out"
    start = time.perf_counter()
    subprocess.run([str(BIN / "filament-lab"), "sim", "--preset", "paper", "--set",
                    f"kappa={kappa}", "--set", f"seed={seed}", "--set",
                    f"record_every={record_every}", "--duration", str(duration), "--out",
                    str(bag), "--quiet"], check=True)
    sim_s = time.perf_counter() - start
    start = time.perf_counter()
    subprocess.run([str(BIN / "filament-lab"), "reprocess", str(bag), "--out", str(out),
                    "--quiet"], check=True)
    reprocess_s = time.perf_counter() - start
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    # time_unit_s = 1 in the paper preset: seconds in the bag are τ̃.
    t = np.array([float(r["t"]) for r in rows])
    s = np.array([float(r["mean_cluster_size"]) for r in rows])
    windows = [m for m in (_mean(t, s, a, a + 800) for a in np.arange(12_000, t[-1] - 799, 800))
               if m is not None]
    k_eff = summary["k_eff"]
    return {"kappa": kappa, "duration": duration, "record_every": record_every,
            "sim_wall_s": sim_s, "reprocess_wall_s": reprocess_s,
            "s_L": summary["s_L"], "s_L_err": summary["s_L_err"],
            "saturated": summary["saturated"],
            "tau": 1.0 / k_eff if k_eff else None, "t_star": summary["t_star"],
            "tau_over_t_star": summary["tau_over_t_star"], "lp_over_lc": summary["lp_over_lc"],
            "W_over_D": summary["W_over_D"], "first_s": float(s[0]),
            **{f"s_at_{a}": _mean(t, s, a - 100, a + 100) for a in (500, 2500, 5000)},
            "s_10000_12000": _mean(t, s, 10_000, 12_000),
            "s_windows_after_12000": [min(windows), max(windows)] if windows else None,
            "half_s": float(s[len(s) // 2:3 * len(s) // 4].mean()),
            "plateau_s": float(s[3 * len(s) // 4:].mean())}


def _f(value: float | None, fmt: str) -> str:
    return "null" if value is None else format(value, fmt)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kappa", type=float, action="append",
                        help="bending stiffness κ (kT), repeatable (default: the preset's 1)")
    parser.add_argument("--duration", type=float, default=20_000.0,
                        help="simulated time per run, τ̃ (default 20 000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--record-every", type=float, default=2.0,
                        help="frame interval, τ̃ (default 2: fine enough for the ballistic t*)")
    parser.add_argument("--keep", type=Path,
                        help="keep the bags and the reprocess reports (plots) in this directory")
    parser.add_argument("--json", type=Path, help="also write the numbers to this file")
    args = parser.parse_args(argv)
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        work = args.keep or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        for kappa in args.kappa or [1.0]:
            try:
                r = collect(kappa, args.duration, args.seed, work, args.record_every)
            except subprocess.CalledProcessError as err:
                print(f"bench_collection: {err.cmd[1]} failed (exit {err.returncode})",
                      file=sys.stderr)
                return 1
            results.append(r)
            windows = r["s_windows_after_12000"]
            print(f"κ = {kappa:g}, {args.duration:g} τ̃ (frames every {args.record_every:g} τ̃): "
                  f"sim {r['sim_wall_s']:.0f} s, reprocess {r['reprocess_wall_s']:.0f} s; "
                  f"⟨s⟩ {r['first_s']:.2f} at the start, {_f(r['s_at_500'], '.2f')} at 500 τ̃, "
                  f"{_f(r['s_at_2500'], '.2f')} at 2 500, {_f(r['s_at_5000'], '.2f')} at 5 000, "
                  f"{_f(r['s_10000_12000'], '.2f')} over 10 000–12 000 τ̃, "
                  + (f"{windows[0]:.2f}–{windows[1]:.2f} in each 800 τ̃ window after; "
                     if windows else "")
                  + f"{r['half_s']:.2f} (third quarter) → {r['plateau_s']:.2f} (last quarter); "
                  f"fit s_L = ⟨s⟩_L − 1 = {_f(r['s_L'], '.2f')} ± {_f(r['s_L_err'], '.2f')} "
                  f"({'saturated' if r['saturated'] else 'not saturated'}), "
                  f"τ = {_f(r['tau'], '.0f')} τ̃, "
                  f"t* = {_f(r['t_star'], '.0f')} τ̃ (paper ≈ {PAPER_T_STAR:.0f}), "
                  f"τ/t* = {_f(r['tau_over_t_star'], '.1f')} (paper ≈ "
                  f"{PAPER_TAU_OVER_T_STAR:.0f}), ℓ_p/ℓ_c = {_f(r['lp_over_lc'], '.3f')}, "
                  f"W/D = {_f(r['W_over_D'], '.3f')}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"date": time.strftime("%Y-%m-%d"), "seed": args.seed,
                                         "runs": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
