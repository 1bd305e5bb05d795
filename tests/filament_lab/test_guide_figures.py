"""The figures the documentation pages (docs/*.md) and docs/engine.md quote of the benchmarks are
the benchmarks' committed outputs, to the digits written; the paper grid's committed dry run is
self-consistent. The paper's claims themselves are generated (sweeps/figures/claims.md,
tests/filament_lab/test_figures.py) and quoted nowhere by hand.
"""

from __future__ import annotations

import json
import re
from functools import cache

from support import ROOT


@cache
def _guide() -> str:
    """The documentation's pages, one after the other (the guide was split into pages)."""
    return "\n".join(p.read_text() for p in sorted((ROOT / "docs").glob("*.md")))


def _number(text: str) -> float:
    return float(text.replace(" ", "").replace("−", "-"))


def _step(text: str) -> float:
    """The rounding step a number is written to: 1 for "84", 0.01 for "0.66", 10 for
    "4 820" (τ in τ̃ is quoted to three or four figures)."""
    if "." in text:
        return 10.0 ** -len(text.split(".")[1])
    digits = text.replace(" ", "")
    return 10.0 ** (len(digits) - len(digits.rstrip("0"))) if len(digits) >= 4 else 1.0


N = r"(\d[\d ]*)"  # a whole number, thousands separated by a space
X = r"(\d+\.\d+)"  # a decimal


def test_the_collection_run_as_its_benchmark_wrote_it():
    """The guide's and docs/engine.md's figures of the paper-length run are those of
    `bench/results/bench_collection.json` (written by `bench_collection.py --json`)."""
    result = json.loads((ROOT / "bench" / "results" / "bench_collection.json").read_text())
    r = next(run for run in result["runs"] if run["kappa"] == 1.0)
    readme = _guide()
    engine = (ROOT / "docs" / "engine.md").read_text()
    for text, pattern, values in (
            (readme, rf"{X} over\n10 000–12 000 τ̃, {X}–{X} in each 800 τ̃ window after",
             (r["s_10000_12000"], *r["s_windows_after_12000"])),
            (readme, rf"s_L = ⟨s⟩_L − 1 = {X} ± {X}, τ = {N} τ̃, t\* = {N} τ̃ \(ballistic\), "
                     rf"ℓ_p/ℓ_c = {X}, W/D = {X}",
             (r["s_L"], r["s_L_err"], r["tau"], r["t_star"], r["lp_over_lc"], r["W_over_D"])),
            (engine, rf"⟨s⟩ rises from {X} to {X} at 500 τ̃,\n  creeps to {X} by 2 500 τ̃, rises "
                     rf"fastest between 2 500 and 5 000 τ̃ \({X} at 5 000\), and\n  levels off: "
                     rf"{X} over 10 000–12 000 τ̃ and {X}–{X} in each 800 τ̃ window",
             (r["first_s"], r["s_at_500"], r["s_at_2500"], r["s_at_5000"], r["s_10000_12000"],
              *r["s_windows_after_12000"])),
            (engine, rf"\| fit s_L = ⟨s⟩_L − 1 [^|]*\| {X} ± {X} \(s_L/N_t = {X}\)",
             (r["s_L"], r["s_L_err"], r["s_L"] / 600)),
            (engine, rf"\| τ = 1/k_eff \| {N} τ̃", (r["tau"],)),
            (engine, rf"\| t\* = D/v̄ \| {N} τ̃", (r["t_star"],)),
            (engine, rf"\| τ/t\* \| {X} \|", (r["tau_over_t_star"],)),
            (engine, rf"\| ℓ_p/ℓ_c, W/D \| {X}, {X} \|", (r["lp_over_lc"], r["W_over_D"]))):
        found = re.search(pattern, text)
        assert found, pattern
        for quoted, value in zip(found.groups(), values, strict=True):
            assert abs(_number(quoted) - value) <= _step(quoted) / 2 + 1e-9, (pattern, quoted)
    assert r["saturated"] and r["record_every"] == 2.0


def test_the_paper_grids_dry_run_as_committed():
    """The paper grid's estimate is the last line of the committed
    `sweep --dry-run` output, and its two-core hours are the core-hours over 2 × 0.915 (the
    parallel efficiency bench_engine --paper-length measured), not the core-hours halved."""
    from filament_lab.sweep_estimate import LONG_RUN_FACTOR, PARALLEL_EFFICIENCY

    last = (ROOT / "sweeps" / "paper_grid.dry-run.txt").read_text().splitlines()[-1]
    found = re.match(r"estimate: (\d+) to (\d+) core-hours .*; (\d+) to (\d+) h on 2 workers",
                     last)
    assert found, last
    low, high, wall_low, wall_high = map(int, found.groups())
    for core_h, wall_h in ((low, wall_low), (high, wall_high)):
        assert abs(core_h / (2 * PARALLEL_EFFICIENCY) - wall_h) <= 1, (core_h, wall_h)
    # Both constants are the benchmark's committed figures (LONG_RUN_FACTOR was 1.2 where the
    # benchmark printed 1.14).
    bench = (ROOT / "bench" / "results" / "bench_engine_paper_length.txt").read_text()
    assert f"the two cores give {2 * PARALLEL_EFFICIENCY:.2f}x one core" in bench
    assert f"averages {LONG_RUN_FACTOR:.2f}x the fresh time per step" in bench
    assert f"a long run is {LONG_RUN_FACTOR:g}× slower" in last
