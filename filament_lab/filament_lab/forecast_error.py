"""How good the live forecast of s_L is, as a function of the elapsed t/t*: leave-one-out.

Each saturated run in turn is held out, with every other seed of its point (its siblings would
otherwise vouch for it). The master curve is fitted on the rest, and the run is
replayed from what its summary keeps: at each elapsed time t = x t*, W is the median of the
latest :data:`LIVE_W_WINDOWS` sweep-width windows closed by then (analysis_node's default
``max_W_windows``) and the ⟨s⟩(t) series is the run's committed thinned series up to t (every
frame at the start, geometric thinning later: ``sweep_run.thin_timeseries``). The forecast is
:class:`filament_lab_analysis.forecast.SizeForecast`, the object analysis_node publishes from, and
the truth
is the run's final s_L. The curve alone, the series fit alone, the current ⟨s⟩ − 1 and a
baseline that knows nothing of the run (the mean ⟨s̃⟩_L of the runs fitted, times its N_t) are
scored beside it: a forecast is worth its name where it beats the baseline.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_analysis.forecast import MasterCurve, SizeForecast

#: analysis_node's default ``max_W_windows``: live, W is the median of the latest this many.
LIVE_W_WINDOWS = 20
#: Elapsed times scored, in units of the run's t*.
ELAPSED_T_STAR = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 35.0, 50.0, 100.0, 200.0)
#: The scored forecasts, in the table's order.
METHODS = ("forecast", "curve", "series", "current", "baseline")


@dataclass(frozen=True)
class HeldOut:
    """One saturated run as the scoring needs it (SI units)."""

    name: str
    s_L: float
    point: str
    W_over_D: float
    n_tracers: int
    arena_diameter_m: float
    t_star_s: float
    widths_m: np.ndarray
    ends_s: np.ndarray
    t_s: np.ndarray
    mean_size: np.ndarray


def held_out_run(name: str, summary: dict[str, Any], series: Path, *,
                 point: str | None = None) -> HeldOut | None:
    """The run, or None when it lacks what the replay needs (saturation, t*, the windows'
    end times: summaries written before they were kept, or a series). ``point`` names the
    parameters it shares with its other seeds (default: its own name)."""
    widths, ends = summary.get("W_distribution_m"), summary.get("W_window_end_s")
    needed = (summary.get("s_L"), summary.get("W_over_D"), summary.get("t_star"),
              summary.get("arena_diameter_m"))
    if not summary.get("saturated") or any(v is None for v in needed) or not widths \
            or ends is None or len(ends) != len(widths) or not series.is_file():
        return None
    with series.open(newline="") as stream:
        rows = list(csv.DictReader(stream))
    t = np.array([float(r["t"]) for r in rows])
    s = np.array([float(r["mean_cluster_size"] or "nan") for r in rows])
    return HeldOut(name=name, s_L=float(summary["s_L"]), point=point or name,
                   W_over_D=float(summary["W_over_D"]),
                   n_tracers=int(summary["n_tracers"]),
                   arena_diameter_m=float(summary["arena_diameter_m"]),
                   t_star_s=float(summary["t_star"]), widths_m=np.asarray(widths, float),
                   ends_s=np.asarray(ends, float), t_s=t, mean_size=s)


def score(runs: list[HeldOut]) -> list[dict[str, Any]]:
    """Every (run, elapsed t/t*) forecast, leave-one-out, as table rows.

    Returns:
        Rows with ``run``, ``t_over_t_star``, ``truth`` (the final s_L), for each method its
        value and ``METHOD_rel_err`` (value / truth − 1), ``low``/``high`` (the forecast's
        95 % interval), ``covered`` and ``series_weight``. A run is left out when fewer than three
        runs of other points remain to fit the curve.
    """
    rows = []
    for run in runs:
        others = [r for r in runs if r.point != run.point]
        if len(others) < 3:
            continue
        s_norm = np.array([r.s_L / r.n_tracers for r in others])
        curve = MasterCurve.fit(np.array([r.W_over_D for r in others]), s_norm,
                                n_tracers=np.array([r.n_tracers for r in others]))
        baseline = float(s_norm.mean()) * run.n_tracers
        span = run.t_s[-1] / run.t_star_s
        for x in ELAPSED_T_STAR:
            if x > span:
                break
            rows.append(_at(run, curve, x * run.t_star_s, baseline) | {"t_over_t_star": x})
    return rows


def _at(run: HeldOut, curve: MasterCurve | None, t_s: float,
        baseline: float) -> dict[str, Any]:
    closed = run.widths_m[run.ends_s <= t_s][-LIVE_W_WINDOWS:]
    w_over_d = float(np.median(closed)) / run.arena_diameter_m if len(closed) else None
    seen = run.t_s <= t_s
    t, s = run.t_s[seen], run.mean_size[seen]
    # t*: the run's (live, analysis_node has its own reading of it from the first passages).
    both = SizeForecast(curve).compute(W_over_D=w_over_d, n_tracers=run.n_tracers,
                                       t_s=t, mean_size=s, t_star_s=run.t_star_s)
    tail = s[t >= 0.9 * t_s]
    values = {"forecast": both.s_L, "curve": both.curve_s_L, "series": both.series_s_L,
              "current": float(np.nanmean(tail)) - 1 if len(tail) else None,
              "baseline": baseline}
    interval = both.interval
    row: dict[str, Any] = {"run": run.name, "truth": run.s_L, "W_over_D_so_far": w_over_d}
    for method, value in values.items():
        row[method] = value
        row[f"{method}_rel_err"] = None if value is None else value / run.s_L - 1
    row.update(low=interval[0] if interval else None, high=interval[1] if interval else None,
               covered=None if interval is None else
               interval[0] <= run.s_L <= (math.inf if interval[1] is None else interval[1]),
               series_weight=both.series_weight)
    return row


def summarise(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per elapsed t/t*: runs scored, median and largest |relative error| of each method,
    and the share of runs whose final s_L lies in the forecast's 95 % interval."""
    out = []
    for x in sorted({r["t_over_t_star"] for r in rows}):
        at = [r for r in rows if r["t_over_t_star"] == x]
        line: dict[str, Any] = {"t_over_t_star": x, "n_runs": len(at)}
        for method in METHODS:
            errors = np.array([abs(r[f"{method}_rel_err"]) for r in at
                               if r[f"{method}_rel_err"] is not None])
            line[f"{method}_median"] = float(np.median(errors)) if len(errors) else None
            line[f"{method}_max"] = float(errors.max()) if len(errors) else None
            line[f"{method}_n"] = len(errors)
        covered = [r["covered"] for r in at if r["covered"] is not None]
        line["coverage"] = sum(covered) / len(covered) if covered else None
        out.append(line)
    return out


def write(rows: list[dict[str, Any]], table: list[dict[str, Any]], out: Path) -> None:
    """``forecast_error.csv`` (per elapsed time), ``forecast_runs.csv`` (per run and time),
    ``forecast_error.md`` and ``forecast_error.png`` in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, data in (("forecast_error.csv", table), ("forecast_runs.csv", rows)):
        with (out / name).open("w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=list(data[0]), lineterminator="\n")
            writer.writeheader()
            writer.writerows([{k: _cell(v) for k, v in r.items()} for r in data])
    lines = ["Median (largest) |forecast / final s_L − 1| over the runs that reach t, and · how "
             "many runs each method gave a number for (none before W is measured; the fit "
             "alone only where ⟨s⟩(t) fits at all).", "",
             "| t/t* | runs | forecast | master curve alone | ⟨s⟩(t) fit alone "
             "| ⟨s⟩ − 1 now | baseline: the other points' mean | final s_L in the 95 % "
             "interval |",
             "|---:|---:|---|---|---|---|---|---:|"]
    for r in table:
        cells = [f"{r[m + '_median']:.0%} ({r[m + '_max']:.0%}) · {r[m + '_n']}"
                 if r[m + "_n"] else "–" for m in METHODS]
        cover = "–" if r["coverage"] is None else f"{r['coverage']:.0%}"
        lines.append(f"| {r['t_over_t_star']:g} | {r['n_runs']} | " + " | ".join(cells)
                     + f" | {cover} |")
    (out / "forecast_error.md").write_text("\n".join(lines) + "\n", encoding="utf-8")

    fig, ax = plt.subplots(figsize=(5.6, 4.0), layout="constrained")
    x = np.array([r["t_over_t_star"] for r in table])
    labels = {"forecast": "forecast (curve + series)", "curve": "master curve alone",
              "series": "⟨s⟩(t) fit alone", "current": "⟨s⟩ − 1 so far",
              "baseline": "baseline: the other points' mean ⟨s̃⟩_L"}
    for method, style in zip(METHODS, ("C3o-", "C0s--", "C2^--", "k.:", "C7x-.")):
        y = np.array([np.nan if r[method + "_median"] is None else r[method + "_median"]
                      for r in table])
        big = method == "forecast"  # drawn open and large: it often lies on the curve's
        ax.plot(x, 100 * y, style, lw=1.2, ms=8 if big else 4, mfc="none" if big else None,
                label=labels[method])
    ax.set(xscale="log", yscale="log", xlabel="elapsed t / t*",
           ylabel="median |forecast / final s_L − 1| (%)",
           title=f"Forecast of s_L, leave-one-out over {len({r['run'] for r in rows})} runs")
    ax.legend(fontsize=7)
    fig.savefig(out / "forecast_error.png", dpi=120)
    plt.close(fig)


def _cell(value: Any) -> Any:
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.6g}"
    return "" if value is None else value
