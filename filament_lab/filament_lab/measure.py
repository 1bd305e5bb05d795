"""The paper's results measured the paper's way, each with the runs it rests on.

Each function takes the runs' :class:`~filament_lab.results.Point` objects and returns a plain
dict for ``figures.json`` (SI units; the simulator's are σ and τ̃ at its default unit of one).
Which quantity each uses, and where the text allows two readings, is said in docs/analysis.md
and in the entries themselves (``reading`` keys). ``claims.md`` is written from these.
"""

from __future__ import annotations

import csv
import functools
import math
from collections.abc import Sequence
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_analysis.growth import fit_cluster_decay, fit_growth, observed_level
from filament_lab_analysis.pipeline import (
    LATE_MIN_T_STAR,  # the late window (.tex line 1029: "< 100 t*")
)

from .results import Point, difference, power_law, seed_stats

__all__ = ["LATE_MIN_T_STAR", "S2_WINDOWS", "T_STAR_READINGS", "TAU_READINGS", "W_CONVENTIONS",
           "collapse", "companions_of", "fig3", "master_curve", "master_curve_by_window",
           "mean_radius", "orderings", "pooled_passage", "series_of", "sweeping_model",
           "t_star", "tau_over_t_star", "table_s2", "unsaturated"]

#: τ's readings: Eq. 1 with its start fitted, Eq. 1 forced through ⟨s(0)⟩ = 1 (the paper's
#: literal form, .tex line 142), the relaxation of the number of clusters, Eq. 1 on the
#: weight-average size Σ s² n_s / N_t.
TAU_READINGS = ("eq1_free", "eq1_forced", "n_clusters", "weight_average")
#: t*'s readings (filament_lab_analysis.spatial): the run's median passage; one value per system,
#: the median
#: of every run's passages pooled (the paper gives one t* per system, .tex line 149); D over
#: the ballistic speed; D over the speed along the contour.
T_STAR_READINGS = ("passage", "passage_system", "ballistic", "contour")
#: The sweeping model's W in cells from its half-width w: the stack's 2w + 1 (design.md), the
#: 2w − 1 cells the SI rule lifts (x − w < x_t < x + w, .tex lines 979–980), and the SI's own
#: w read as the width itself (w = 2w* + 1, .tex line 970).
W_CONVENTIONS = {"2w+1": lambda w: 2 * w + 1, "2w-1": lambda w: 2 * w - 1, "w": lambda w: w}
#: Table S2's windows, as summary.json's psd keys.
S2_WINDOWS = ("start", "15 t*", "late")


def _sim(points: list[Point]) -> list[Point]:
    return [p for p in points if p.runs[0].record.system != "toy"]


def series_of(run: Any) -> dict[str, np.ndarray] | None:
    """The run's time series (thinned where committed) as arrays; None without one. Read once
    per file: the orderings, the τ readings and the plots all ask for it."""
    if run.timeseries is None:
        return None
    stat = run.timeseries.stat()  # a file rewritten in place is read again
    return _read_series(run.timeseries, stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=512)
def _read_series(path: Path, _mtime_ns: int, _size: int) -> dict[str, np.ndarray] | None:
    with path.open(newline="") as stream:
        rows = list(csv.DictReader(stream))
    if not rows:
        return None
    return {k: np.array([float(r[k]) if r[k] not in ("", None) else np.nan for r in rows])
            for k in rows[0]}


def _observed(run: Any) -> float | None:
    ts = series_of(run)
    if ts is None or "mean_cluster_size" not in ts:
        return run.record.s_L_observed
    return observed_level(ts["t"], ts["mean_cluster_size"])


def _stats_of(point: Point, name: str, *, saturated: bool) -> dict[str, Any]:
    return seed_stats(point.values(
        lambda r: getattr(r.record, name) if (r.record.saturated or not saturated) else None))


def master_curve(points: list[Point]) -> dict[str, Any]:
    """Fig. 4 on the simulator's saturated runs: ⟨s̃⟩_L = s_L / N_t against W/D (the paper's
    quantity), and s_L against W/D, each with its bootstrap over points; the W/D reached, and
    the exponent in the lower and the upper half of that range (where it leaves W²)."""
    runs = [(i, r) for i, p in enumerate(_sim(points)) for r in p.runs
            if r.record.saturated and r.record.W_over_D and r.record.s_L]
    x = np.array([r.record.W_over_D for _, r in runs], dtype=float)
    groups = np.array([i for i, _ in runs])
    out: dict[str, Any] = {
        "quantity": "s_norm_L",
        "reading": "⟨s̃⟩_L = s_L / N_t = prefactor · (W/D)^W_exponent, the simulator's "
                   "saturated runs; intervals: Student over runs and bootstrap over points",
        "fit": power_law(x, np.array([r.record.s_norm_L for _, r in runs], float), groups),
        "fit_s_L": power_law(x, np.array([r.record.s_L for _, r in runs], float), groups),
        "W_over_D_range": [float(x.min()), float(x.max())] if len(x) else None}
    means = {i: float(np.mean(x[groups == i])) for i in np.unique(groups)}
    if len(means) >= 6:
        cut = float(np.median(list(means.values())))
        for half, pick in (("lower", [means[g] <= cut for g in groups]),
                           ("upper", [means[g] > cut for g in groups])):
            mask = np.array(pick)
            out[f"fit_{half}_half"] = power_law(
                x[mask], np.array([r.record.s_norm_L for _, r in runs], float)[mask],
                groups[mask])
        out["split_W_over_D"] = cut
    return out


def sweeping_model(points: list[Point]) -> dict[str, Any]:
    """The sweeping model's ⟨s̃⟩_L against W/L under each W convention, and with w = 1 left
    out (its W is one to three cells, where the lattice decides)."""
    runs = [(i, r) for i, p in enumerate(points) for r in p.runs
            if r.record.system == "toy" and r.record.saturated and r.record.s_norm_L
            and p.get("w") is not None]
    if not runs:
        return {}
    w = np.array([float(dict(r.params)["w"]) for _, r in runs])
    size = (2 * w + 1) / np.array([r.record.W_over_D for _, r in runs], dtype=float)  # L
    y = np.array([r.record.s_norm_L for _, r in runs], dtype=float)
    groups = np.array([i for i, _ in runs])
    out: dict[str, Any] = {"reading": "⟨s̃⟩_L = s_L / N_t against W/L, L the box side"}
    for name, width in W_CONVENTIONS.items():
        out[f"W={name}"] = power_law(width(w) / size, y, groups)
    keep = w >= 2
    out["W=2w+1, w>=2"] = power_law((2 * w[keep] + 1) / size[keep], y[keep], groups[keep])
    return out


def fig3(points: list[Point]) -> dict[str, Any]:
    """Fig. 3 per point: ℓ_p/ℓ_c, ⟨s̃⟩_L over the saturated seeds, the level reached over all
    seeds; and ⟨s̃⟩_L against ℓ_p/ℓ_c fitted over the saturated runs."""
    rows, x, y, g = [], [], [], []
    for i, point in enumerate(_sim(points)):
        rows.append({"point": point.label, "n_runs": len(point.runs),
                     "n_saturated": sum(r.record.saturated for r in point.runs),
                     "lp_over_lc": _stats_of(point, "lp_over_lc", saturated=False),
                     "W_over_D": _stats_of(point, "W_over_D", saturated=False),
                     "s_norm_L": _stats_of(point, "s_norm_L", saturated=True),
                     "s_L": _stats_of(point, "s_L", saturated=True),
                     "s_L_observed": seed_stats(point.values(_observed))})
        for r in point.runs:
            if r.record.saturated and r.record.lp_over_lc and r.record.s_norm_L:
                x.append(r.record.lp_over_lc)
                y.append(r.record.s_norm_L)
                g.append(i)
    return {"points": rows, "fit_s_norm_L_vs_lp_over_lc": power_law(
        np.array(x), np.array(y), np.array(g))}


def orderings(points: list[Point]) -> dict[str, Any]:
    """The paper's two orderings (.tex line 151), point against point on the level reached
    over all seeds (Welch): ``flexible`` compares, at each N and N_t, each κ with the next
    stiffer one; ``longer`` compares, at each κ and N_t, each N with the next longer one."""
    sim = [p for p in _sim(points) if p.get("kappa") is not None]

    def level(p: Point) -> np.ndarray:
        return p.values(_observed)

    out: dict[str, list[dict[str, Any]]] = {"flexible": [], "longer": []}
    for axis, fixed, varied in (("flexible", "n_beads", "kappa"), ("longer", "kappa", "n_beads")):
        held = sorted({(p.get(fixed), p.get("n_tracers")) for p in sim},
                      key=lambda v: (float(v[0] or 0), float(v[1] or 0)))
        for value, n_tracers in held:  # at one N_t: another N_t is another density
            row = sorted((p for p in sim if p.get(fixed) == value
                          and p.get("n_tracers") == n_tracers),
                         key=lambda p: float(p.get(varied) or 0))
            pairs = pairwise(row) if axis == "flexible" else ((b, a) for a, b in pairwise(row))
            for first, second in pairs:  # first should collect more than second
                d = difference(level(first), level(second))
                out[axis].append({"more": first.label, "less": second.label, **d,
                                  "verdict": _verdict(d)})
    return out


def _verdict(d: dict[str, Any]) -> str:
    if d["ci95"] is None:
        return "fewer than two seeds: not tested"
    if not d["resolved"]:
        return "not resolved: the seed scatter is larger than the difference"
    return "yes" if d["difference"] > 0 else "no: the reverse"


def _tau_fits(run: Any) -> dict[str, float | None]:
    """τ (s) under each reading, where that fit has saturated (k·T ≥ 3 and the verdict of
    :func:`filament_lab_analysis.growth.fit_growth`); None otherwise."""
    ts = series_of(run)
    out: dict[str, float | None] = dict.fromkeys(TAU_READINGS)
    if ts is None:
        return out
    t = ts["t"]
    for name, fit in (("eq1_free", fit_growth(t, ts["mean_cluster_size"])),
                      ("eq1_forced", fit_growth(t, ts["mean_cluster_size"], start=1.0)),
                      ("weight_average", fit_growth(t, ts["weight_mean_size"])
                       if "weight_mean_size" in ts else None)):
        out[name] = fit.tau_s if fit is not None and fit.saturated else None
    decay = fit_cluster_decay(t, ts["n_clusters"]) if "n_clusters" in ts else None
    out["n_clusters"] = decay.tau_s if decay is not None and decay.k_T >= 3 else None
    return out


def _t_stars(run: Any, companion: Any | None, pooled: float | None = None
             ) -> dict[str, float | None]:
    """t* (s) under each reading: the run's own where its summary has it, else its
    companion's (the finely sampled rerun of the same point and seed); ``passage_system`` is
    ``pooled``."""
    out: dict[str, float | None] = {"passage_system": pooled}
    for name in ("passage", "ballistic", "contour"):
        value = getattr(run.record, f"t_star_{name}")
        if value is None and companion is not None:
            value = getattr(companion.record, f"t_star_{name}")
        out[name] = value
    return out


def _transits(run: Any, companion: Any | None) -> list[float]:
    """The run's wall-to-wall transits (s) from its summary, else its companion's."""
    for source in (run, companion):
        values = ((source.summary or {}).get("passage_times_s") or []) if source else []
        if values:
            return [float(v) for v in values]
    return []


def pooled_passage(points: list[Point], companions: dict[tuple[Any, ...], Any]
                   ) -> tuple[float | None, int]:
    """The median of every simulated run's transits pooled, and how many there are."""
    values = [v for p in _sim(points) for r in p.runs
              for v in _transits(r, companions.get(_companion_key(r)))]
    return (float(np.median(values)) if values else None), len(values)


def tau_over_t_star(points: list[Point], companions: dict[tuple[Any, ...], Any]
                    ) -> dict[str, Any]:
    """τ/t* under each (τ reading, t* reading) pair: per point over its seeds, and across the
    points their mean, the coefficient of variation of the point means, and Spearman's ρ of
    the point means against ℓ_p/ℓ_c and against ℓ_c/D (the paper: "nearly independent of
    filament length and stiffness", .tex line 149, ≈ 35)."""
    from scipy import stats

    table: dict[str, Any] = {}
    per_point = []
    pooled, _ = pooled_passage(points, companions)
    for point in _sim(points):
        entries = []
        for run in point.runs:
            taus = _tau_fits(run)
            stars = _t_stars(run, companions.get(_companion_key(run)), pooled)
            entries.append((taus, stars))
        per_point.append((point, entries))
    for tau_name in TAU_READINGS:
        for star_name in T_STAR_READINGS:
            rows, means, lp, lc = [], [], [], []
            for point, entries in per_point:
                ratios = [tau / star for t, s in entries
                          for tau, star in [(t[tau_name], s[star_name])] if tau and star]
                st = seed_stats(ratios)
                rows.append({"point": point.label, **st})
                lp_mean = seed_stats(point.values(lambda r: r.record.lp_over_lc))["mean"]
                lc_mean = seed_stats(point.values(lambda r: r.record.lc_over_D))["mean"]
                if st["mean"] is not None and lp_mean and lc_mean:
                    means.append(st["mean"])
                    lp.append(lp_mean)
                    lc.append(lc_mean)
            summary: dict[str, Any] = {"n_points": len(means)}
            if len(means) >= 3:
                m = np.array(means)
                summary.update(mean=float(m.mean()), cv=float(m.std(ddof=1) / m.mean()),
                               spearman_lp=_spearman(stats, lp, m),
                               spearman_lc=_spearman(stats, lc, m))
            table[f"{tau_name}/{star_name}"] = {"points": rows, "across_points": summary}
    return table


def _spearman(stats: Any, x: list[float], y: np.ndarray) -> dict[str, float]:
    result = stats.spearmanr(x, y)
    return {"rho": float(result.statistic), "p": float(result.pvalue)}


def _companion_key(run: Any) -> tuple[Any, ...]:
    params = dict(run.params)
    return (params.get("n_beads", str(run.record.n_beads)), params.get("kappa"),
            str(run.record.n_tracers), params.get("seed"))


def companions_of(runs: list[Any]) -> dict[tuple[Any, ...], Any]:
    """The finely sampled reruns by (N, κ, N_t, seed), for :func:`tau_over_t_star`."""
    return {_companion_key(r): r for r in runs}


def t_star(points: list[Point], companions: dict[tuple[Any, ...], Any]) -> dict[str, Any]:
    """t* per reading over every simulated run (the paper's one value per system, ≈ 70 τ̃,
    .tex lines 72 and 149): the median over runs and its range, from the runs' own summaries
    or their finely sampled reruns."""
    out: dict[str, Any] = {}
    for name in ("passage", "ballistic", "contour"):
        values = [v for p in _sim(points) for r in p.runs
                  for v in [_t_stars(r, companions.get(_companion_key(r)))[name]] if v]
        out[name] = {"n_runs": len(values),
                     "median": float(np.median(values)) if values else None,
                     "range": [float(min(values)), float(max(values))] if values else None}
    pooled, count = pooled_passage(points, companions)
    out["passage_system"] = {"median": pooled, "n_transits": count}
    # The pool mixes tracer numbers (the collapse runs' N_t = 100 and 250 beside 600): the
    # same median per N_t, to show whether the tracers slow the filament's passages.
    by_n: dict[int, list[Point]] = {}
    for point in _sim(points):
        first = next((r for r in point.runs if r.record.n_tracers is not None), None)
        if first is not None:
            by_n.setdefault(int(first.record.n_tracers), []).append(point)
    out["passage_system_by_n_tracers"] = [
        {"n_tracers": n, **dict(zip(("median", "n_transits"),
                                    pooled_passage(group, companions)))}
        for n, group in sorted(by_n.items())]
    return out


def mean_radius(points: list[Point]) -> dict[str, Any]:
    """⟨r⟩/R at the start and the end of every saturated simulated run, the measured uniform
    start (mean over all runs) beside the paper's 2/3, and full centralisation d_p √N_t / 3
    (.tex line 155)."""
    rows, starts = [], []
    for point in _sim(points):
        for run in point.runs:
            rec = run.record
            if not rec.arena_diameter_m or rec.mean_radius_start_m is None:
                continue
            radius = rec.arena_diameter_m / 2
            starts.append(rec.mean_radius_start_m / radius)
            if rec.saturated and rec.mean_radius_end_m is not None:
                rows.append({"name": run.name, "point": point.label, "n_beads": rec.n_beads,
                             "r_start_over_R": rec.mean_radius_start_m / radius,
                             "r_end_over_R": rec.mean_radius_end_m / radius})
    central = None
    first = next((r for p in _sim(points) for r in p.runs if r.summary), None)
    if first is not None and first.summary.get("r_centralised_m") and \
            first.record.arena_diameter_m:
        central = first.summary["r_centralised_m"] / (first.record.arena_diameter_m / 2)
    return {"runs": rows, "uniform_start_measured": seed_stats(starts),
            "uniform_paper": 2 / 3, "centralised": central}


def table_s2(points: list[Point], extra: Sequence[Any] = ()) -> dict[str, Any]:
    """Table S2: the fitted exponent −γ of P(s) ∝ s^(−γ) e^(−s/s*) per window, per system and
    link factor: the mean over runs of each run's fit, with the runs' scatter, beside the fit
    to the runs' pooled counts. ``extra``: finely sampled reruns and runs read under other
    link rules (``--readings``), taken first: a run counts once per window under its name (a
    rerun is its long run's start). The windows sit at multiples of the run's t*, so only runs
    whose t* is the passage reading count (a summary from before it placed them by the
    ballistic one); the late window counts only in runs of at least :data:`LATE_MIN_T_STAR` t*.
    """
    from filament_lab_analysis.distribution import fit_power_law_cutoff

    groups: dict[tuple[str, float], list[Any]] = {}
    for run in list(extra) + [r for p in points for r in p.runs]:
        if run.summary and run.summary.get("psd"):
            factor = float(run.summary.get("link_factor") or 1.2)
            groups.setdefault((run.record.system, factor), []).append(run)
    out: dict[str, Any] = {}
    for (system, factor), runs in sorted(groups.items()):
        entry: dict[str, Any] = {}
        for window in S2_WINDOWS:
            per_run, pooled = [], np.zeros(1)
            seen: set[str] = set()  # a rerun and its long run share a name and their start
            for run in runs:
                w = run.summary["psd"].get(window)
                rec = run.record
                if not w or run.name in seen or rec.t_star_reading != "passage" or (
                        window == "late" and not (rec.t_star and (rec.duration_s or 0)
                                                  >= LATE_MIN_T_STAR * rec.t_star)):
                    continue
                seen.add(run.name)
                if w.get("fit"):
                    per_run.append(-float(w["fit"]["gamma"]))
                if w.get("counts"):
                    c = np.asarray(w["counts"], dtype=float)
                    size = max(len(c), len(pooled))
                    pooled = np.pad(pooled, (0, size - len(pooled))) + np.pad(c, (0, size - len(c)))
            fit = fit_power_law_cutoff(pooled) if pooled.sum() else None
            entry[window] = {"per_run": seed_stats(per_run),
                             "pooled": None if fit is None else {
                                 "exponent": -fit.gamma, "exponent_err": fit.gamma_err,
                                 "inv_s_star": fit.inv_s_star}}
        out[f"{system} link_factor={factor:g}"] = entry
    return out


def collapse(points: list[Point]) -> dict[str, Any]:
    """SI Fig. S5: ⟨s̃⟩_L at the same (N, κ) for each N_t, over the saturated seeds."""
    by: dict[tuple[str | None, str | None], dict[str, Any]] = {}
    for point in _sim(points):
        key = (point.get("n_beads"), point.get("kappa"))
        stats = _stats_of(point, "s_norm_L", saturated=True)
        if stats["n"]:
            by.setdefault(key, {})[str(point.get("n_tracers"))] = stats
    return {f"N = {n}, κ = {k}": v for (n, k), v in by.items() if len(v) >= 2}


def unsaturated(points: list[Point]) -> list[dict[str, Any]]:
    """The points with a run that has not saturated: the level reached (an observation) beside
    the unsaturated fit's s_L (an extrapolation, named as one)."""
    rows = []
    for point in _sim(points):
        open_runs = [r for r in point.runs if not r.record.saturated]
        if not open_runs or not any(r.record.n_frames > 1 for r in open_runs):
            continue
        fits = [((r.summary or {}).get("growth") or {}).get("s_L") for r in open_runs]
        rows.append({"point": point.label, "n_unsaturated": len(open_runs),
                     "n_runs": len(point.runs),
                     "s_L_observed": seed_stats([v for r in open_runs
                                                 for v in [_observed(r)] if v is not None]),
                     "s_L_extrapolated": seed_stats([float(v) for v in fits
                                                     if isinstance(v, (int, float))]),
                     "duration_s": max(r.record.duration_s or 0.0 for r in open_runs)})
    return rows


def finite(value: Any) -> Any:
    """NaN and infinities as None, recursively (JSON)."""
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def master_curve_by_window(points: list[Point], readings: dict[str, dict[str, Any]],
                           kinematics: dict[str, Any]) -> dict[str, Any]:
    """The master curve's exponent (⟨s̃⟩_L of the long runs against W/D) with W read under each
    of the paper's windows: ℓ_c of travel over the whole run (the default); and on the finely
    sampled rerun of the same seed, ℓ_c of travel, the crossing (D of travel) and an interval t*.
    ``readings``: run name → reading name → the reading's slim summary (``--readings``);
    ``kinematics``: run name → the rerun."""
    runs = [(i, r) for i, p in enumerate(_sim(points)) for r in p.runs
            if r.record.saturated and r.record.s_norm_L]

    def fit(read: Any) -> dict[str, Any] | None:
        picked = [(i, r, read(r)) for i, r in runs]
        picked = [(i, r, x) for i, r, x in picked if x]
        if len(picked) < 3:
            return None
        return power_law(np.array([x for *_, x in picked]),
                         np.array([r.record.s_norm_L for _, r, _ in picked]),
                         np.array([i for i, *_ in picked]))

    def rerun(r: Any) -> float | None:
        return kinematics[r.name].record.W_over_D if r.name in kinematics else None

    def reading(name: str) -> Any:
        return lambda r: (readings.get(r.name, {}).get(name) or {}).get("W_over_D")

    return {"contour, whole run": fit(lambda r: r.record.W_over_D),
            "contour, rerun": fit(rerun),
            "crossing, rerun": fit(reading("W_crossing")),
            "t*, rerun": fit(reading("W_t_star"))}
