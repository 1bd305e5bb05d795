"""The README's table of the paper's claims quotes the committed sweeps' summaries.

Each number the table gives for a run of `sweeps/fig3` or `sweeps/arena` (τ/t*, t*, τ, s_L,
ℓ_p/ℓ_c, ⟨r⟩/R, W/D) is read back from the README next to the words that name it and compared
with that run's `report/summary.json`, to the precision the README prints. A table that was
written from an earlier state of a sweep, or rounded wrongly, fails here.
"""

from __future__ import annotations

import json
import re
from functools import cache

import pytest
from support import ROOT


@cache
def run(sweep: str, name: str) -> dict:
    return json.loads((ROOT / "sweeps" / sweep / name / "report" / "summary.json").read_text())


def fig3(n: int, kappa: float) -> dict:
    return run("fig3", f"n_beads={n}_kappa={kappa}_seed=0")


def arena(n: int, d: float) -> dict:
    return run("arena", f"n_beads={n}_arena_diameter={d}_seed=0")


def tau(summary: dict) -> float:
    return 1 / summary["growth"]["k_eff"]  # τ = 1/k_eff (saturated or not: the fit's value)


def s_l(summary: dict) -> float:
    return summary["s_L"] if summary["saturated"] else summary["growth"]["s_L"]


def radius(summary: dict, end: str) -> float:
    return summary[f"mean_radius_{end}_m"] / (summary["arena_diameter_m"] / 2)


@cache
def table() -> str:
    text = (ROOT / "README.md").read_text()
    start = text.index("## The paper's claims beside what the stack measures")
    return text[start:text.index("### The live forecast", start)]


def _number(text: str) -> float:
    return float(text.replace(" ", "").replace("−", "-"))


def _step(text: str) -> float:
    """The rounding step a number is written to: 1 for "84", 0.01 for "0.66", 10 for
    "4 820" (τ in τ̃ is quoted to three or four figures)."""
    if "." in text:
        return 10.0 ** -len(text.split(".")[1])
    digits = text.replace(" ", "")
    return 10.0 ** (len(digits) - len(digits.rstrip("0"))) if len(digits) >= 4 else 1.0


def check(pattern: str, *values: float, step: float | None = None) -> None:
    """The numbers the README gives in the groups of ``pattern`` are ``values`` rounded to
    the digits written (or to ``step``: 100 for "τ ≈ 13 600")."""
    found = re.search(pattern, table())
    assert found, f"the README no longer says {pattern!r}"
    for text, value in zip(found.groups(), values, strict=True):
        tolerance = (step or _step(text)) / 2 + 1e-9
        assert abs(_number(text) - value) <= tolerance, (pattern, text, value)


N = r"(\d[\d ]*)"  # a whole number, thousands separated by a space
X = r"(\d+\.\d+)"  # a decimal


def test_t_star_row():
    check(rf"the Fig. 3 sweep's runs \(`summary.json` `t_star`\): {N} τ̃ at N = 37, κ = 10; {N} τ̃ "
          rf"at N = 9, κ = 10; {N} τ̃ at N = 9, κ = 3; {N} τ̃ at N = 9, κ = 0.1",
          *(fig3(n, k)["t_star"] for n, k in ((37, 10.0), (9, 10.0), (9, 3.0), (9, 0.1))))


def test_tau_over_t_star_row():
    for n, k, pattern in ((37, 0.1, rf"κ = 0.1: about {N} \(τ ≈ {N} τ̃, t\* = {N} τ̃\)"),
                          (37, 3.0, rf"κ = 3: about {N} \(τ ≈ {N} τ̃, t\* = {N} τ̃\)")):
        s = fig3(n, k)
        check(pattern, tau(s) / s["t_star"], tau(s), s["t_star"])
    for pattern, (n, k) in ((rf"κ = 10: {N} \(τ = {N} τ̃, t\* = {N} τ̃\)", (37, 10.0)),):
        s = fig3(n, k)
        check(pattern, s["tau_over_t_star"], tau(s), s["t_star"])
    for n in (28, 18):
        for k, pattern in ((0.1, rf"N = {n}: κ = 0.1: {N} \(t\* = {N} τ̃\)"),
                           (3.0, rf"N = {n}: κ = 0.1: \d+ \(t\* = \d+ τ̃\); κ = 3: {N} \({N} τ̃\)"),
                           (10.0, rf"N = {n}:[^;]*;[^;]*; κ = 10: {N} \({N} τ̃\)")):
            s = fig3(n, k)
            check(pattern, s["tau_over_t_star"], s["t_star"])
    check(rf"N = 9: κ = 3: {N}; κ = 10: {N}; κ = 0.1: about {N} \(τ ≈ {N} τ̃",
          fig3(9, 3.0)["tau_over_t_star"], fig3(9, 10.0)["tau_over_t_star"],
          tau(fig3(9, 0.1)) / fig3(9, 0.1)["t_star"], tau(fig3(9, 0.1)))


def test_the_rounded_tau_values_within_their_hundreds():
    for n, k in ((37, 0.1), (37, 3.0), (9, 0.1)):
        s = fig3(n, k)
        assert not s["saturated"]  # the README calls these fits unsaturated
    for pattern, s in ((rf"about \d+ \(τ ≈ {N} τ̃, t\* = 222", fig3(37, 0.1)),
                       (rf"about \d+ \(τ ≈ {N} τ̃, t\* = 135", fig3(37, 3.0)),
                       (rf"about \d+ \(τ ≈ {N} τ̃, not saturated", fig3(9, 0.1))):
        check(pattern, tau(s), step=100)


def test_arena_row():
    for n, d, pattern in (
            (9, 30.0, rf"N = 9: τ/t\* = {N} at D = 30 σ \(τ = {N} τ̃, t\* = {N} τ̃\)"),
            (9, 40.0, rf"{N} at D = 40 σ \({N}, {N}\), \d+ at D = 50"),
            (18, 40.0, rf"N = 18: {N} at D = 40 σ \({N}, {N}\)")):
        s = arena(n, d)
        check(pattern, s["tau_over_t_star"], tau(s), s["t_star"])
    check(rf"{N} at D = 50 σ \({N}, {N}\); N = 18",
          fig3(9, 3.0)["tau_over_t_star"], tau(fig3(9, 3.0)), fig3(9, 3.0)["t_star"])
    check(rf"N = 18: \d+ at D = 40 σ \(\d[\d ]*, \d+\), {N} at D = 50 σ \({N}, {N}\)",
          fig3(18, 3.0)["tau_over_t_star"], tau(fig3(18, 3.0)), fig3(18, 3.0)["t_star"])
    check(rf"s_L rises with the density: {X} → {X} → {X}", fig3(9, 3.0)["s_L"],
          arena(9, 40.0)["s_L"], arena(9, 30.0)["s_L"])


@pytest.mark.parametrize("n,runs", [
    (9, ((3.0, "at κ = 3"), (10.0, "and at κ = 10"), (0.1, "≥"))),
    (18, ((0.1, ""), (3.0, ""), (10.0, ""))),
    (28, ((0.1, ""), (3.0, ""), (10.0, ""))),
])
def test_flexible_row_s_l_and_lp(n, runs):
    row = next(line for line in table().splitlines()
               if line.startswith("| more flexible filaments collect more"))
    part = row[row.index(f"N = {n}:"):]
    part = part[:part.index(". N = ") if ". N = " in part else len(part)]
    numbers = [_number(x) for x in re.findall(r"(?<!κ = )\d+\.\d+", part)]
    expected = []
    for k, _ in runs:
        expected += [s_l(fig3(n, k)), fig3(n, k)["lp_over_lc"]]
    if n == 9:  # "7.2 at κ = 3 (0.66) and at κ = 10 (2.0)": one s_L for both, then the ℓ_p
        expected = [s_l(fig3(9, 3.0)), fig3(9, 3.0)["lp_over_lc"], fig3(9, 10.0)["lp_over_lc"],
                    s_l(fig3(9, 0.1)), fig3(9, 0.1)["lp_over_lc"]]
        assert round(s_l(fig3(9, 10.0)), 1) == round(s_l(fig3(9, 3.0)), 1)
    assert len(numbers) == len(expected), (part, numbers)
    for got, value in zip(numbers, expected, strict=True):
        assert abs(got - value) <= 0.05 + 1e-9 if got >= 1 else abs(got - value) <= 0.005, (
            n, part, got, value)


def test_flexible_row_n37_and_the_lengths_row():
    check(rf"N = 37: ≥ {X} \({X}\), ≥ {X} \({X}\), neither saturated at 30 000 τ̃, and {X} "
          rf"\({X}\)", s_l(fig3(37, 0.1)), fig3(37, 0.1)["lp_over_lc"], s_l(fig3(37, 3.0)),
          fig3(37, 3.0)["lp_over_lc"], fig3(37, 10.0)["s_L"], fig3(37, 10.0)["lp_over_lc"])
    for k, pattern in ((3.0, rf"at κ = 3: N = 9 → 18 → 28 → 37 gives {X} → {X} → {X} → ≥ {X}"),
                       (10.0, rf"at κ = 10: {X} → {X} → {X} → {X}")):
        check(pattern, *(s_l(fig3(n, k)) for n in (9, 18, 28, 37)))
    check(rf"at κ = 0.1: N = 18 → 28 → 37 gives {X} → {X} → ≥ {X} \(N = 9 has not saturated: "
          rf"≥ {X}\)", *(s_l(fig3(n, 0.1)) for n in (18, 28, 37, 9)))


def test_radius_row():
    row = next(line for line in table().splitlines()
               if line.startswith("| long filaments centralise"))
    for n, pattern in ((18, rf"goes {X} → {X} \(N = 18, κ = 0.1\), {X} → {X} \(κ = 3\), {X} → "
                            rf"{X} \(κ = 10\)"),
                       (28, rf"N = 28: {X} → {X} \(κ = 0.1\), {X} \(κ = 3\), {X} \(κ = 10\)"),
                       (37, rf"N = 37: {X} → {X} \(κ = 0.1\), {X} \(κ = 3\), {X} \(κ = 10\)")):
        found = re.search(pattern, row)
        assert found, pattern
        got = [float(g) for g in found.groups()]
        if n == 18:
            want = [radius(fig3(18, k), e) for k in (0.1, 3.0, 10.0) for e in ("start", "end")]
        else:
            want = [radius(fig3(n, 0.1), "start"), radius(fig3(n, 0.1), "end"),
                    radius(fig3(n, 3.0), "end"), radius(fig3(n, 10.0), "end")]
        for g, w in zip(got, want, strict=True):
            assert abs(g - w) <= 0.0005 + 1e-9, (n, g, w)


def test_master_curve_range():
    saturated = [s for s in (fig3(n, k) for n in (9, 18, 28, 37) for k in (0.1, 3.0, 10.0))
                 if s["saturated"]]
    check(rf"over W/D = {X}–{X}", min(s["W_over_D"] for s in saturated),
          max(s["W_over_D"] for s in saturated))


def _readme() -> str:
    return (ROOT / "README.md").read_text()


def _fig3_runs() -> list[dict]:
    return [fig3(n, k) for n in (9, 18, 28, 37) for k in (0.1, 3.0, 10.0)]


def test_the_sweeps_wall_time():
    import csv

    with (ROOT / "sweeps" / "fig3" / "sweep.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    total = [float(r["wall_s_total"]) for r in rows if r.get("wall_s_total")]
    hours = (sum(total) + sum(float(r["wall_s"]) for r in rows if not r.get("wall_s_total")))
    check(rf"records {X} h of wall time \(`wall_s_total` where a\nrun has it, (\d+) of the (\d+)",
          hours / 3600, len(total), len(rows))


def test_the_late_window_and_the_distance_from_the_paper_in_table_s2():
    late = [(s["psd"]["late"]["t_from_s"] / s["t_star"], s["psd"]["late"]["t_to_s"] / s["t_star"])
            for s in _fig3_runs()]
    check(rf"from {N}–{N} t\* to its end at {N}–{N} t\*", min(a for a, _ in late),
          max(a for a, _ in late), min(b for _, b in late), max(b for _, b in late))
    cells = json.loads((ROOT / "sweeps" / "figures" / "figures.json").read_text())["table_s2"]
    paper = {"start": -7.2, "15 t*": -2.3}
    sigma = {w: abs(cells["sim"][w]["exponent"] - paper[w]) / cells["sim"][w]["exponent_err"]
             for w in paper}
    check(rf"at 15 t\*, close \({X} σ\); at the start, flatter than the paper's \({X} σ\)",
          sigma["15 t*"], sigma["start"])


def test_the_forecast_paragraphs():
    saturated = [s["tau_over_t_star"] for s in _fig3_runs() if s["saturated"]]
    found = re.search(rf"3 τ ≈ {N}–{N} t\*", _readme())
    assert found, "3 τ ≈ …"
    for text, value in zip(found.groups(), (3 * min(saturated), 3 * max(saturated)),
                           strict=True):
        assert abs(_number(text) - value) <= 0.5, (text, value)
    curve = json.loads((ROOT / "analysis" / "analysis" / "data" / "master_curve.json")
                       .read_text())
    ratios = []
    for n, d in ((9, 30.0), (9, 40.0), (18, 40.0)):
        s = arena(n, d)
        at = curve["prefactor"] * s["W_over_D"] ** curve["exponent"] - 1  # s_L on the curve
        ratios.append(s["s_L"] / at)
    found = re.search(rf"their s_L is {X}–{X}× the curve's", _readme())
    assert found, "their s_L is …× the curve's"
    for text, value in zip(found.groups(), (min(ratios), max(ratios)), strict=True):
        assert abs(_number(text) - value) <= 0.05 + 1e-9, (text, value)


def test_the_collection_run_as_its_benchmark_wrote_it():
    """The README's and docs/engine.md's figures of the paper-length run are those of
    `bench/results/bench_collection.json` (written by `bench_collection.py --json`)."""
    result = json.loads((ROOT / "bench" / "results" / "bench_collection.json").read_text())
    r = next(run for run in result["runs"] if run["kappa"] == 1.0)
    readme = _readme()
    engine = (ROOT / "docs" / "engine.md").read_text()
    for text, pattern, values in (
            (readme, rf"{X} over\n10 000–12 000 τ̃, {X}–{X} in each 800 τ̃ window after",
             (r["s_10000_12000"], *r["s_windows_after_12000"])),
            (readme, rf"s_L = ⟨s⟩_L − 1 = {X} ± {X}, τ = {N} τ̃, t\* = {N} τ̃ \(ballistic\), "
                     rf"ℓ_p/ℓ_c = {X}, W/D = {X}",
             (r["s_L"], r["s_L_err"], r["tau"], r["t_star"], r["lp_over_lc"], r["W_over_D"])),
            (readme, rf"N = 37, κ = 1: τ = {N} τ̃, t\* = {N} τ̃, τ/t\* = {X} \(`bench_collection",
             (r["tau"], r["t_star"], r["tau_over_t_star"])),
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
    """The README's estimate of the paper's whole grid is the last line of the committed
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
    check(rf"estimates {N} to\n{N} core-hours, {N} to {N} h on this machine's two cores",
          low, high, wall_low, wall_high)
    # Both constants are the benchmark's committed figures (LONG_RUN_FACTOR was 1.2 where the
    # benchmark printed 1.14).
    bench = (ROOT / "bench" / "results" / "bench_engine_paper_length.txt").read_text()
    assert f"the two cores give {2 * PARALLEL_EFFICIENCY:.2f}x one core" in bench
    assert f"averages {LONG_RUN_FACTOR:.2f}x the fresh time per step" in bench
    assert f"a long run is {LONG_RUN_FACTOR:g}× slower" in last
