"""``claims.md``: the paper's claims, quoted with their line numbers, beside what was measured.

Each claim names the words it tests (``quote``, found verbatim on line ``line`` of
``collecting-particles-active-filaments.tex``; the tests check this against the paper), the
value measured with its interval, the runs it rests on, the rule that turns the two into a
verdict, and the verdict. The numbers come from ``figures.json`` (:mod:`filament_lab.measure`)
and nothing here is typed by hand: the README and the docs link this file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["CLAIMS", "Claim", "write"]

PAPER = "collecting-particles-active-filaments.tex"


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and how it is judged.

    Attributes:
        name: Short name.
        line: Its line in the paper's .tex.
        quote: Words found verbatim on that line.
        rule: How the verdict follows from the measurement, in words.
        judge: figures.json → (measured, rests on, verdict), three texts.
    """

    name: str
    line: int
    quote: str
    rule: str
    judge: Callable[[dict[str, Any]], tuple[str, str, str]]


def _ci(fit: dict[str, Any] | None) -> tuple[float, float] | None:
    if not fit:
        return None
    return tuple(fit.get("W_exponent_ci95_bootstrap") or fit.get("exponent_ci95_bootstrap")
                 or fit.get("W_exponent_ci95") or fit.get("exponent_ci95"))  # type: ignore


def _exponent(fit: dict[str, Any] | None) -> float | None:
    if not fit:
        return None
    return fit.get("W_exponent", fit.get("exponent"))


def _none() -> tuple[str, str, str]:
    return "not measured", "no runs among the inputs", "not tested"


def _sweeping(result: dict[str, Any]) -> tuple[str, str, str]:
    model = result.get("sweeping_model")
    if not model:
        return _none()
    parts = []
    for name, fit in model["conventions"].items():
        if fit:
            low, high = _ci(fit) or (float("nan"),) * 2
            parts.append(f"{name}: {fit['exponent']:.2f} ({low:.2f}…{high:.2f})")
    low, high = _ci(model)  # type: ignore[misc]
    verdict = "agrees" if low <= 2 <= high else "disagrees"
    return ("⟨s̃⟩_L ∝ (W/L)^b; b under each W convention, 95 % bootstrap over points: "
            + "; ".join(parts),
            f"{model['n_runs']} saturated sweeping-model runs",
            f"{verdict} (W = 2w + 1; {_spread(model['conventions'])})")


def _spread(conventions: dict[str, Any]) -> str:
    values = [f["exponent"] for f in conventions.values() if f]
    return f"the convention moves b by {max(values) - min(values):.2f}" if values else ""


def _master(result: dict[str, Any]) -> tuple[str, str, str]:
    curve = result.get("master_curve")
    if not curve:
        return _none()
    low, high = _ci(curve)  # type: ignore[misc]
    wd = curve["W_over_D_range"]
    verdict = "agrees" if low <= 2 <= high else "disagrees: the exponent's interval excludes 2"
    return (f"⟨s̃⟩_L ∝ (W/D)^{curve['W_exponent']:.2f} (95 % bootstrap {low:.2f}…{high:.2f}; "
            f"Student {curve['W_exponent_ci95'][0]:.2f}…{curve['W_exponent_ci95'][1]:.2f}) "
            f"over W/D = {wd[0]:.3f}–{wd[1]:.3f}, r² = {curve['r2']:.2f}",
            f"{curve['n_runs']} saturated simulated runs at {curve['n_points']} points", verdict)


def _large_w(result: dict[str, Any]) -> tuple[str, str, str]:
    curve = result.get("master_curve") or {}
    low_half, high_half = curve.get("lower_half"), curve.get("upper_half")
    if not low_half or not high_half:
        return ("not measured", "fewer than six points, or too few in one half", "not tested")
    a, b = _ci(low_half), _ci(high_half)
    overlap = a is not None and b is not None and a[0] <= b[1] and b[0] <= a[1]
    return (f"exponent below W/D = {curve['split_W_over_D']:.3f}: {low_half['exponent']:.2f} "
            f"({a[0]:.2f}…{a[1]:.2f}); above: {high_half['exponent']:.2f} "  # type: ignore
            f"({b[0]:.2f}…{b[1]:.2f})",  # type: ignore[index]
            f"{low_half['n_points']} + {high_half['n_points']} points",
            "not resolved: the two halves' intervals overlap" if overlap
            else "resolved: the exponent changes across the range")


def _t_star(result: dict[str, Any]) -> tuple[str, str, str]:
    stars = result.get("t_star") or {}
    passage = stars.get("passage") or {}
    others = "; ".join(f"{k}: {v['median']:.0f} τ̃ ({v['range'][0]:.0f}–{v['range'][1]:.0f}, "
                       f"{v['n_runs']} runs)" for k, v in stars.items()
                       if isinstance(v, dict) and v.get("median")
                       and k not in ("passage", "passage_system"))
    system = stars.get("passage_system") or {}
    by_n = [g for g in stars.get("passage_system_by_n_tracers") or () if g.get("median")]
    if system.get("median"):
        split = "".join(f"; N_t = {g['n_tracers']}: {g['median']:.0f} τ̃ ({g['n_transits']})"
                        for g in by_n) if len(by_n) > 1 else ""
        others = (f"one per system, every run's transits pooled: {system['median']:.0f} τ̃ "
                  f"({system['n_transits']} transits{split}); " + others)
    if not passage.get("median"):
        return (f"passage: no run with two transits among the inputs; {others or '—'}",
                "—", "not tested (the paper's reading is not measured)")
    value = system.get("median") or passage["median"]
    ok = abs(value / 70 - 1) <= 0.2
    return (f"passage (the paper's reading): median of the runs' medians "
            f"{passage['median']:.0f} τ̃ ({passage['range'][0]:.0f}–{passage['range'][1]:.0f}); "
            f"{others}", f"{passage['n_runs']} simulated runs",
            f"{value:.0f} τ̃: " + ("agrees (within 20 %)" if ok
                                  else "disagrees (more than 20 % off 70 τ̃)"))


def _tau(result: dict[str, Any]) -> tuple[str, str, str]:
    table = result.get("tau_over_t_star") or {}
    rows = []
    best = None
    for pair, entry in table.items():
        across = entry["across_points"]
        if "mean" not in across:
            continue
        flat = across["cv"] <= 0.25 and all(  # an undefined ρ (one ℓ_c) shows no trend
            (across[k]["p"] is None or across[k]["p"] >= 0.05)
            for k in ("spearman_lp", "spearman_lc"))
        rows.append(f"{pair}: {across['mean']:.0f}, CV {across['cv']:.0%} over "
                    f"{across['n_points']} points" + (" (flat)" if flat else ""))
        if best is None or across["cv"] < best[1]:
            best = (pair, across["cv"], flat, across["mean"])
    if best is None:
        return _none()
    near = abs(best[3] / 35 - 1) <= 0.3
    return ("mean over points of τ/t* and the points' coefficient of variation, per τ/t* "
            "reading: " + "; ".join(rows),
            "the points whose τ fit of that reading saturated",
            f"flattest reading {best[0]} (CV {best[1]:.0%}): "
            + ("nearly independent of N and κ" if best[2] else "still varies with N or κ")
            + (", and ≈ 35" if near else f", at {best[3]:.0f} rather than 35"))


def _ordering(axis: str) -> Callable[[dict[str, Any]], tuple[str, str, str]]:
    def judge(result: dict[str, Any]) -> tuple[str, str, str]:
        rows = (result.get("orderings") or {}).get(axis) or []
        if not rows:
            return _none()
        counts = {"yes": 0, "no": 0, "open": 0}
        shown = []
        for row in rows:
            key = "yes" if row["verdict"] == "yes" else "no" if row["verdict"].startswith(
                "no") else "open"
            counts[key] += 1
            diff = row["difference"]
            ci = row["ci95"]
            shown.append(f"{row['more']} vs {row['less']}: {diff:+.2f}"
                         + (f" ({ci[0]:+.2f}…{ci[1]:+.2f})" if ci else " (one seed)"))
        return ("difference of the level reached (⟨s⟩ − 1, last tenth), Welch 95 %: "
                + "; ".join(shown), f"{len(rows)} pairs of neighbouring points",
                f"{counts['yes']} pairs yes, {counts['no']} the reverse, {counts['open']} not "
                "resolved by the seeds")
    return judge


def _radius(result: dict[str, Any]) -> tuple[str, str, str]:
    radius = result.get("mean_radius") or {}
    runs = radius.get("runs") or []
    if not runs:
        return _none()
    by: dict[int, list[float]] = {}
    for r in runs:
        by.setdefault(int(r["n_beads"]), []).append(r["r_end_over_R"] - r["r_start_over_R"])
    start = radius["uniform_start_measured"]
    parts = [f"N = {n}: {sum(v) / len(v):+.3f} ({len(v)} runs)" for n, v in sorted(by.items())]
    return (f"change of ⟨r⟩/R from start to end, mean over saturated runs: {'; '.join(parts)}; "
            f"uniform start measured {start['mean']:.3f} (paper 2/3), full centralisation "
            f"{radius['centralised']:.2f}" if radius.get("centralised") else "",
            f"{len(runs)} saturated runs", "see the changes: negative is toward the centre")


def _table_s2(result: dict[str, Any]) -> tuple[str, str, str]:
    table = result.get("table_s2") or {}
    paper = {"start": -7.2, "15 t*": -2.3, "late": -1.3}
    parts, scores = [], []
    for group, entry in table.items():
        if not group.startswith("sim"):
            continue
        cells, agree, tested = [], 0, 0
        for window, value in paper.items():
            per = entry[window]["per_run"]
            if per["mean"] is None:
                cells.append(f"{window}: —")
                continue
            sd = per["sd"] or 0.0
            cells.append(f"{window}: {per['mean']:.2f} ± {sd:.2f} ({per['n']})")
            tested += 1
            agree += bool(sd) and abs(per["mean"] - value) <= 2 * sd
        parts.append(f"{group.removeprefix('sim ')}: " + ", ".join(cells))
        scores.append((agree, tested, group.removeprefix("sim ")))
    if not parts:
        return _none()
    verdict = "; ".join(f"{g}: {a} of {t}" for a, t, g in scores)
    best = max(scores)
    return ("mean ± sd over runs (how many) of each run's fitted exponent: " + "; ".join(parts),
            "the simulated runs' P(s) windows placed by the passage t* (late: runs of at least "
            "50 t*)",
            f"windows within two run-to-run standard deviations of the paper's −7.2 / −2.3 / "
            f"−1.3: {verdict}; closest reading of line 83: {best[2]}")


def _w_window(result: dict[str, Any]) -> tuple[str, str, str]:
    fits = result.get("master_curve_by_W_window") or {}
    parts = []
    for name, fit in fits.items():
        if fit:
            low, high = _ci(fit)  # type: ignore[misc]
            parts.append(f"{name}: {fit['exponent']:.2f} ({low:.2f}…{high:.2f}, "
                         f"{fit['n_points']} points)")
    if not parts:
        return _none()
    values = [f["exponent"] for f in fits.values() if f]
    return ("the master curve's exponent with W under each window, 95 % bootstrap: "
            + "; ".join(parts), "saturated runs with W read each way",
            f"the window moves the exponent by {max(values) - min(values):.2f}")


def _collapse(result: dict[str, Any]) -> tuple[str, str, str]:
    groups = result.get("collapse") or {}
    wide = {k: v for k, v in groups.items() if len(v) >= 3}
    if not wide:
        return ("not measured with three N_t", f"{len(groups)} (N, κ) points with two N_t",
                "not tested")
    parts = []
    for key, by_nt in wide.items():
        parts.append(f"{key}: " + ", ".join(f"N_t = {nt}: {s['mean']:.4f}"
                                            for nt, s in sorted(by_nt.items(),
                                                                key=lambda i: int(i[0]))))
    return ("⟨s̃⟩_L by N_t: " + "; ".join(parts), f"{len(wide)} (N, κ) points",
            "see the values: a collapse is equal ⟨s̃⟩_L across N_t")


def _open(result: dict[str, Any]) -> tuple[str, str, str]:
    rows = result.get("unsaturated") or []
    if not rows:
        return ("every point saturated", "—", "—")
    parts = [f"{r['point']}: reached {r['s_L_observed']['mean']:.1f}"
             + (f", extrapolated {r['s_L_extrapolated']['mean']:.1f}"
                if r["s_L_extrapolated"]["mean"] is not None else "")
             + f" ({r['n_unsaturated']} of {r['n_runs']} runs open at "
             f"{r['duration_s']:.0f} τ̃)" for r in rows]
    return ("; ".join(parts), f"{len(rows)} points",
            "a lower bound is the level reached; the extrapolation is not one")


CLAIMS = (
    Claim("the sweeping model scales as W²", 172, "The dashed line shows the predicted scaling",
          "agrees when 2 lies in the bootstrap 95 % interval of the exponent", _sweeping),
    Claim("the simulations collapse on the master curve", 167,
          "all data from Fig.~\\ref{fig:Effect_Length_and_Flexibility}\\textbf{F} collapse",
          "agrees when 2 lies in the bootstrap 95 % interval of the simulator's exponent",
          _master),
    Claim("the simulations deviate from W² at larger W", 198,
          "our simulation results deviate from the predicted scaling at larger values of $W$",
          "resolved when the exponents of the lower and upper half of the W/D range have "
          "disjoint bootstrap intervals", _large_w),
    Claim("t* ≈ 70 τ̃ in the simulations", 149, "Simulations: \\(t^*\\approx 70~\\tilde{\\tau}\\)",
          "agrees when the system's t* (every run's transits pooled; else the median of the "
          "runs') lies within 20 % of 70 τ̃", _t_star),
    Claim("τ/t* ≈ 35, nearly independent of length and stiffness", 149,
          "this characteristic timescale \\( \\tau \\) is nearly independent of filament length "
          "and stiffness",
          "nearly independent when the point means' coefficient of variation is at most 25 % "
          "and neither Spearman ρ (against ℓ_p/ℓ_c, ℓ_c/D) has p < 0.05; ≈ 35 within 30 %",
          _tau),
    Claim("more flexible filaments collect more", 151,
          "longer and more flexible filaments tend to generate larger clusters",
          "yes for a pair when Welch's 95 % interval of (more flexible − stiffer) lies above 0",
          _ordering("flexible")),
    Claim("longer filaments collect more", 151,
          "longer and more flexible filaments tend to generate larger clusters",
          "yes for a pair when Welch's 95 % interval of (longer − shorter) lies above 0",
          _ordering("longer")),
    Claim("long filaments centralise the particles", 157,
          "long active filaments (\\( \\ell_c/D \\gtrsim 0.8 \\)) tend to aggregate particles "
          "toward the center",
          "the change of ⟨r⟩/R over the run, per N: negative is toward the centre", _radius),
    Claim("Table S2: the P(s) exponents, simulation", 1027, "& -2.1 & -7.2       & -6.7 & -2.4",
          "agrees for a window when the paper's value lies within two run-to-run standard "
          "deviations of the runs' mean", _table_s2),
    Claim("W from the superimposed footprint, under the paper's windows", 165,
          "in the period of time that the filament takes to cross the arena",
          "reported side by side (the text gives three windows: lines 165, 250, 947)",
          _w_window),
    Claim("N_t collapse of ⟨s̃⟩_L", 153, "scaling by the total number of particles",
          "a collapse is equal ⟨s̃⟩_L across N_t at the same (N, κ)", _collapse),
    Claim("points that did not saturate", 142,
          "\\langle s(t) \\rangle = 1 + \\langle s \\rangle_L",
          "the level reached (⟨s⟩ − 1 over the last tenth) is the honest '≥'", _open),
)


def write(result: dict[str, Any], path: Path) -> None:
    """Write ``claims.md`` from figures.json."""
    lines = ["# The paper's claims beside what the stack measures", "",
             f"Generated by `filament-lab figures` from `figures.json` (inputs: "
             f"{', '.join(result.get('inputs') or []) or '—'}). Line numbers are those of "
             f"`{PAPER}`; every interval comes from the scatter between runs and seeds.", "",
             "| claim | paper | measured | rests on | verdict rule | verdict |",
             "|---|---|---|---|---|---|"]
    for claim in CLAIMS:
        measured, rests, verdict = claim.judge(result)
        cells = [claim.name, f"line {claim.line}", measured, rests, claim.rule, verdict]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
