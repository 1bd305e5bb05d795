"""``filament-lab figures``: the paper's figures from sweeps, reprocessed reports and bags.

Inputs, any mix:
- a sweep folder (``sweep.csv`` inside): every finished run, each read from its
  ``NAME/report/summary.json`` (or its row, for the sweeping model);
- a report folder (``summary.json`` inside, from ``filament-lab reprocess``);
- a bag (rosbag2 directory or ``.mcap``), reprocessed on the way.

Outputs in ``--out``:
- ``fig3_s_norm_vs_lp.png``: ⟨s̃⟩_L = (⟨s⟩_L − 1)/N_t against ℓ_p/ℓ_c, by N and by system;
- ``tau_over_t_star.png``: τ/t* against ℓ_p/ℓ_c and ℓ_c/D, with the paper's τ/t* ≈ 35;
- ``fig4_master_curve.png``: ⟨s⟩_L against W/D, the fitted power law with its exponent and
  95 % interval, the W² line, and the sweeping-model points;
- ``collapse_n_tracers.png``: ⟨s⟩_L and (⟨s⟩_L − 1)/N_t against ℓ_p/ℓ_c, by N_t (SI Fig. S5);
- ``mean_radius.png``: ⟨r⟩(t)/R against t/t* for the shortest and the longest filament;
- ``psd_windows.png``: P(s) in the paper's three windows for one run (``--run``);
- ``table_s2.csv`` and ``table_s2.md``: the P(s) exponents per window and system (the counts of
  each system's runs pooled);
- ``figures.json``: every fitted number with its uncertainty, and the runs used;
- ``master_curve.json``: the master curve as :class:`analysis.forecast.MasterCurve` reads it,
  for the live forecast of s_L (``sweeps/make_master_curve.py`` packages the committed one);
- ``forecast_error.png``, ``.csv`` and ``.md`` (and ``forecast_runs.csv``): the forecast's error
  against each run's final s_L as a function of the elapsed t/t*, leave-one-out over the
  saturated runs whose summaries keep the sweep-width windows' end times.

Only saturated runs (s_L known) enter the fits; runs whose ⟨s⟩(t) has not saturated are drawn
as open markers at their fitted lower bound.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from analysis.forecast import MasterCurve
from analysis.summary import RunSummary
from bags.errors import FilamentLabError
from bags.values import is_real, is_whole

from .forecast_error import held_out_run, score, summarise
from .forecast_error import write as write_forecast_error

MARKERS = {"sim": "o", "robot": "s", "worm": "^", "toy": "D"}
SYSTEM_NAMES = {"sim": "simulation", "robot": "robots", "worm": "worms", "toy": "sweeping model"}
PAPER_TAU_OVER_T_STAR = 35.0
WINDOWS = ("start", "15 t*", "late")
WINDOW_LABELS = {"start": "0 t*", "15 t*": "≈ 15 t*", "late": "late (last fifth)"}


class FiguresError(FilamentLabError):
    """An input is not a sweep, a report or a bag, or nothing can be drawn."""


@dataclass(frozen=True)
class Run:
    """One run as the figures use it.

    Attributes:
        name: The run's name (its sweep folder name, or the report's / bag's folder name).
        source: The input it came from.
        record: Its scalars.
        summary: Its whole summary.json (P(s) windows, the growth fit), or None (sweeping-model
            rows).
        timeseries: Its timeseries.csv, or None.
        params: Its grid values (sweep rows: kappa, n_beads, …), else empty.
    """

    name: str
    source: str
    record: RunSummary
    summary: dict[str, Any] | None
    timeseries: Path | None
    params: dict[str, str]

    @property
    def s_L_lower(self) -> float | None:
        """s_L if saturated, else the unsaturated fit's value (a lower bound), else None."""
        if self.record.s_L is not None:
            return self.record.s_L
        growth = (self.summary or {}).get("growth") or {}
        value = growth.get("s_L")
        return float(value) if isinstance(value, (int, float)) and value > 0 else None


def _report_run(folder: Path, *, name: str, source: str, params: dict[str, str]) -> Run:
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError) as err:
        raise FiguresError(f"{folder}/summary.json: unreadable ({err})") from None
    if not isinstance(summary, dict):
        raise FiguresError(f"{folder}/summary.json: not a reprocess summary (a JSON mapping)")
    _check_psd(summary.get("psd"), f"{folder}/summary.json")
    _check_nested(summary, f"{folder}/summary.json")
    series = folder / "timeseries_thin.csv"  # a committed sweep's (sweep_run.thin_timeseries)
    if not series.is_file():
        series = folder / "timeseries.csv"
    return Run(name=name, source=source, record=_record(summary, f"{folder}/summary.json"),
               summary=summary, timeseries=series if series.is_file() else None, params=params)


#: Largest scalar of a run that the figures take: no length, time or rate in SI units, nor
#: a cluster size, comes near it; 1e308 is a damaged file.
MAX_VALUE = 1e30


def _record(values: dict[str, Any], where: str) -> RunSummary:
    try:
        record = RunSummary.from_dict(values)
    except (ValueError, TypeError, OverflowError) as err:
        raise FiguresError(f"{where}: {err}") from None
    for name, value in record.to_dict().items():
        if isinstance(value, float) and not math.isfinite(value):
            raise FiguresError(f"{where}: {name} is {value}, not a finite number")
        if is_real(value) and value < 0:
            raise FiguresError(f"{where}: {name} is {value}; no run has a negative {name}")
        if is_real(value) and value > MAX_VALUE:  # matplotlib overflows on such axes
            raise FiguresError(f"{where}: {name} is {value:g}, past any run's (at most "
                               f"{MAX_VALUE:g} in SI units)")
    if not record.n_frames >= 1:  # what reprocess and the sweeps always write
        raise FiguresError(f"{where}: not a run's summary (n_frames is missing or 0)")
    return record


def _is_sweep(path: Path) -> bool:
    """Whether ``path`` is a sweep folder (it has a sweep.csv)."""
    return (path / "sweep.csv").is_file()


def _bag_of(summary_json: Path) -> Path | None:
    """The bag a reprocess summary was computed from, resolved (None if unreadable)."""
    try:
        bag = json.loads(summary_json.read_text()).get("bag")
        return Path(bag).resolve() if isinstance(bag, str) and bag else None
    except (OSError, ValueError, AttributeError):
        return None


def _check_nested(summary: dict[str, Any], where: str) -> None:
    """The parts of a summary beyond its scalars that the figures read: the growth fit (null
    or a mapping of numbers and nulls) and the W windows (null or lists of numbers)."""
    growth = summary.get("growth")
    if growth is not None and not (isinstance(growth, dict) and all(
            growth.get(k) is None or is_real(growth.get(k)) for k in ("s_L", "k_eff"))):
        raise FiguresError(f"{where}: growth is damaged (null, or a mapping with the numbers "
                           "s_L and k_eff)")
    for key in ("W_distribution_m", "W_window_end_s"):
        value = summary.get(key)
        if value is not None and not (isinstance(value, list)
                                      and all(is_real(v) for v in value)):
            raise FiguresError(f"{where}: {key} is damaged (null, or a list of numbers)")


def _check_psd(psd: Any, where: str) -> None:
    """The P(s) windows of a summary as reprocess writes them: each null, or a mapping with
    the window's start and end (s), the cluster counts by size (whole numbers ≥ 0; a committed
    sweep's thinned summaries leave them out) and the fit (null or its numbers)."""
    if psd is None:
        return
    if not isinstance(psd, dict):
        raise FiguresError(f"{where}: psd is not a mapping of windows")
    for window, entry in psd.items():
        if entry is None:
            continue
        if not isinstance(entry, dict):
            raise FiguresError(f"{where}: psd window {window!r} is not a mapping")
        counts = entry.get("counts")
        times = [entry.get(k) for k in ("t_from_s", "t_to_s")]
        if counts is not None and not (
                isinstance(counts, list)
                and all(is_whole(c) and c >= 0 for c in counts)
                and all(is_real(t) for t in times)):
            raise FiguresError(f"{where}: psd window {window!r} is damaged (counts must be whole "
                               "numbers, t_from_s and t_to_s numbers)")
        fit = entry.get("fit")
        if fit is not None and not (isinstance(fit, dict) and all(
                is_real(fit.get(k)) for k in ("gamma", "inv_s_star"))):
            raise FiguresError(f"{where}: psd window {window!r} has a damaged fit (gamma and "
                               "inv_s_star must be numbers)")


def load_runs(paths: list[Path], *, work: Path) -> list[Run]:
    """Every run of the inputs (sweep folders, report folders, bags).

    Raises:
        FiguresError: An input is none of these.
    """
    from analysis.reprocess import reprocess

    runs: list[Run] = []
    for k, path in enumerate(paths):
        if (path / "sweep.csv").is_file():
            try:
                with (path / "sweep.csv").open(encoding="utf-8") as stream:
                    rows = list(csv.DictReader(stream))
            except (UnicodeDecodeError, csv.Error) as err:
                raise FiguresError(f"{path}/sweep.csv: not a sweep table ({err})") from None
            if rows and "name" not in rows[0]:
                raise FiguresError(f"{path}/sweep.csv: not a sweep table (no name column)")
            for line, row in enumerate(rows, start=2):
                if not row.get("name") or None in row or None in row.values():
                    raise FiguresError(f"{path}/sweep.csv, line {line}: not a row of the sweep "
                                       "table (a name and one value per column)")
                report = path / row["name"] / "report"
                params = {key: value for key, value in row.items() if key not in
                          RunSummary.names()}
                if (report / "summary.json").is_file():
                    runs.append(_report_run(report, name=row["name"], source=str(path),
                                            params=params))
                else:
                    series = path / row["name"] / "timeseries.csv"
                    runs.append(Run(name=row["name"], source=str(path),
                                    record=_record(row, f"{path}/sweep.csv, {row['name']}"),
                                    summary=None,
                                    timeseries=series if series.is_file() else None,
                                    params=params))
        elif (path / "summary.json").is_file():
            runs.append(_report_run(path, name=path.name, source=str(path), params={}))
        elif path.suffix == ".mcap" or (path / "metadata.yaml").is_file() or (
                path.is_dir() and list(path.glob("*.mcap"))):
            out = work / f"bag{k}"
            reprocess(path, out, progress=False, report=False)
            runs.append(_report_run(out, name=path.name, source=str(path), params={}))
        elif not path.exists():
            raise FiguresError(f"{path}: no such file or directory")
        else:
            raise FiguresError(f"{path}: not a sweep folder (sweep.csv), a report folder "
                               "(summary.json) or a bag")
    if not runs:
        raise FiguresError("the inputs hold no finished run")
    return runs


def power_law(x: np.ndarray, y: np.ndarray) -> dict[str, Any] | None:
    """Least-squares fit of y = a x^b in log-log: b, its standard error and 95 % interval,
    a; None with fewer than three points."""
    from scipy import stats

    keep = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if len(x) < 3 or np.ptp(np.log(x)) == 0:
        return None
    fit = stats.linregress(np.log(x), np.log(y))
    half = stats.t.ppf(0.975, len(x) - 2) * fit.stderr
    return {"exponent": float(fit.slope), "exponent_err": float(fit.stderr),
            "exponent_ci95": [float(fit.slope - half), float(fit.slope + half)],
            "prefactor": float(np.exp(fit.intercept)),
            "prefactor_log_err": float(fit.intercept_stderr), "n": int(len(x)),
            "r2": float(fit.rvalue**2)}


def table_s2(runs: list[Run]) -> dict[str, dict[str, dict[str, Any] | None]]:
    """P(s) ∝ s^(−γ) e^(−s/s*) fitted per window to each system's pooled counts."""
    from analysis.distribution import fit_power_law_cutoff

    table: dict[str, dict[str, dict[str, Any] | None]] = {}
    for system in sorted({r.record.system for r in runs if r.summary}):
        table[system] = {}
        for window in WINDOWS:
            pooled = np.zeros(1)
            used = 0
            for run in runs:
                entry = ((run.summary or {}).get("psd") or {}).get(window)
                if run.record.system != system or not entry or not entry.get("counts"):
                    continue
                counts = np.asarray(entry["counts"], dtype=np.float64)
                size = max(len(pooled), len(counts))
                pooled = np.pad(pooled, (0, size - len(pooled))) + np.pad(
                    counts, (0, size - len(counts)))
                used += 1
            fit = fit_power_law_cutoff(pooled) if used else None
            table[system][window] = None if fit is None else {
                "exponent": -fit.gamma, "exponent_err": fit.gamma_err,
                "inv_s_star": fit.inv_s_star, "n_runs": used}
    return table


def _write_table_s2(table: dict[str, dict[str, dict[str, Any] | None]], out: Path) -> None:
    systems = list(table)
    with (out / "table_s2.csv").open("w", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["window", *(f"{s}_exponent" for s in systems),
                         *(f"{s}_exponent_err" for s in systems)])
        for window in WINDOWS:
            cells = [table[s][window] for s in systems]
            writer.writerow([WINDOW_LABELS[window],
                             *("" if c is None else f"{c['exponent']:.3g}" for c in cells),
                             *("" if c is None else f"{c['exponent_err']:.2g}" for c in cells)])
    lines = ["| window | " + " | ".join(SYSTEM_NAMES.get(s, s) for s in systems) + " |",
             "|---|" + "---|" * len(systems)]
    for window in WINDOWS:
        cells = [table[s][window] for s in systems]
        lines.append(f"| {WINDOW_LABELS[window]} | " + " | ".join(
            "—" if c is None else f"{c['exponent']:.2f} ± {c['exponent_err']:.2f}"
            for c in cells) + " |")
    (out / "table_s2.md").write_text(
        "P(s) ∝ s^(−γ) e^(−s/s*): the exponent −γ per window, each system's runs pooled\n\n"
        + "\n".join(lines) + "\n")


def _series(path: Path) -> dict[str, np.ndarray]:
    with path.open() as stream:
        rows = list(csv.DictReader(stream))
    return {k: np.array([float(r[k]) if r[k] else np.nan for r in rows]) for k in rows[0]}


def _colour_by(values: list[Any]) -> dict[Any, str]:
    return {v: f"C{i % 10}" for i, v in enumerate(sorted(set(values)))}


def draw(runs: list[Run], out: Path, *, chosen: str | None = None,
         inputs: list[str] | None = None) -> dict[str, Any]:
    """Write every figure, Table S2 and figures.json into ``out``; returns figures.json."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    result: dict[str, Any] = {
        "inputs": inputs or [],
        "runs": [{"name": r.name, "source": r.source, **r.record.row()} for r in runs]}
    by_n = _colour_by([r.record.n_beads for r in runs])

    def scatter(ax: Any, run: Run, x: float | None, y: float | None, colour: str,
                label: str | None) -> bool:
        if x is None or y is None or not (x > 0 and y > 0):
            return False
        marker = MARKERS.get(run.record.system, "D")
        face = colour if run.record.saturated else "none"
        ax.scatter([x], [y], marker=marker, edgecolors=colour, facecolors=face,
                   s=36, label=label, linewidths=1.2)
        return True

    # Fig. 3
    fig, ax = plt.subplots(figsize=(5.6, 4.2), layout="constrained")
    seen: set[tuple] = set()
    for run in runs:
        if run.record.system == "toy":
            continue
        lower = run.s_L_lower
        y = lower / run.record.n_tracers if lower and run.record.n_tracers else None
        key = (run.record.system, run.record.n_beads)
        label = f"{SYSTEM_NAMES.get(key[0], key[0])}, N = {key[1]}" if key not in seen else None
        if scatter(ax, run, run.record.lp_over_lc, y, by_n[run.record.n_beads], label):
            seen.add(key)
    ax.set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c",
           ylabel="⟨s̃⟩_L = (⟨s⟩_L − 1) / N_t",
           title="Fig. 3: flexible filaments collect more (open: not saturated)")
    _legend(ax)
    fig.savefig(out / "fig3_s_norm_vs_lp.png", dpi=120)
    plt.close(fig)
    fit3 = power_law(*_arrays(runs, "lp_over_lc", "s_norm_L"))
    result["fig3"] = {"s_norm_L_vs_lp_over_lc": fit3}

    # τ / t*
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    taus = []
    for run in runs:
        if run.record.system == "toy":
            continue
        colour = by_n[run.record.n_beads]
        scatter(axes[0], run, run.record.lp_over_lc, run.record.tau_over_t_star, colour, None)
        scatter(axes[1], run, run.record.lc_over_D, run.record.tau_over_t_star, colour, None)
        if run.record.tau_over_t_star is not None:
            taus.append((run.record.system, run.record.tau_over_t_star))
    for ax, xlabel in zip(axes, ("ℓ_p / ℓ_c", "ℓ_c / D")):
        ax.axhline(PAPER_TAU_OVER_T_STAR, color="0.5", ls="--", lw=1, label="paper: τ/t* ≈ 35")
        ax.set(xscale="log", yscale="log", xlabel=xlabel, ylabel="τ / t*")
        _legend(ax)
    fig.savefig(out / "tau_over_t_star.png", dpi=120)
    plt.close(fig)
    result["tau_over_t_star"] = {
        system: {"mean": float(np.mean(v)), "sd": float(np.std(v, ddof=1)) if len(v) > 1
                 else None, "n": len(v)}
        for system in sorted({s for s, _ in taus}) for v in [[t for s, t in taus if s == system]]}

    # Fig. 4: the master curve
    fig, ax = plt.subplots(figsize=(5.6, 4.2), layout="constrained")
    seen_systems: set[str] = set()
    for run in runs:
        lower = run.s_L_lower
        y = 1.0 + lower if lower is not None else None
        system = run.record.system
        colour = "k" if system == "toy" else by_n[run.record.n_beads]
        label = SYSTEM_NAMES.get(system, system) if system not in seen_systems else None
        if scatter(ax, run, run.record.W_over_D, y, colour, label):
            seen_systems.add(system)
    data = [r for r in runs if r.record.system != "toy"]
    toy = [r for r in runs if r.record.system == "toy"]
    w_over_d, size_l = _arrays(data, "W_over_D", "s_L", offset=1.0)
    master = power_law(w_over_d, size_l)
    model = power_law(*_arrays(toy, "W_over_D", "s_L", offset=1.0))
    xs = np.array([r.record.W_over_D for r in runs if r.record.W_over_D])
    if master is not None and len(xs):
        grid = np.geomspace(xs.min(), xs.max(), 50)
        lo, hi = master["exponent_ci95"]
        ax.plot(grid, master["prefactor"] * grid ** master["exponent"], "C3-", lw=1,
                label=f"fit: ⟨s⟩_L ∝ (W/D)^{master['exponent']:.2f} (95 %: {lo:.2f}…{hi:.2f})")
        # The W² line through the data's geometric centre.
        mid, ref = np.exp(np.mean(np.log(w_over_d))), np.exp(np.mean(np.log(size_l)))
        ax.plot(grid, ref * (grid / mid) ** 2, "k--", lw=1, label="W² (scaling argument)")
    ax.set(xscale="log", yscale="log", xlabel="W / D", ylabel="⟨s⟩_L",
           title="Fig. 4: the master curve")
    _legend(ax)
    fig.savefig(out / "fig4_master_curve.png", dpi=120)
    plt.close(fig)
    fitted = _saturated_with(data, "W_over_D", "s_L")  # the runs behind w_over_d, size_l
    curve = MasterCurve.fit(w_over_d, size_l,
                            n_tracers=np.array([r.record.n_tracers for r in fitted], float))
    if curve is not None:
        (out / "master_curve.json").write_text(
            json.dumps(_finite(curve.to_dict()), indent=1, ensure_ascii=False) + "\n",
            encoding="utf-8")
    result["master_curve"] = None if master is None else {
        "W_exponent": master["exponent"], "W_exponent_err": master["exponent_err"],
        "W_exponent_ci95": master["exponent_ci95"], "prefactor": master["prefactor"],
        "n_runs": master["n"], "r2": master["r2"],
        "reading": "⟨s⟩_L = prefactor · (W/D)^W_exponent, saturated non-model runs"}
    result["sweeping_model"] = None if model is None else {
        "W_exponent": model["exponent"], "W_exponent_err": model["exponent_err"],
        "W_exponent_ci95": model["exponent_ci95"], "n_runs": model["n"]}

    # The live forecast's error against the elapsed t/t*, leave-one-out (forecast_error.py)
    held = []
    for r in data:
        if r.summary and r.timeseries:
            try:
                h = held_out_run(r.name, r.summary, r.timeseries)
            except (ValueError, KeyError, TypeError):
                raise FiguresError(f"{r.timeseries}: not a timeseries.csv as reprocess writes "
                                   "it (a t and a mean_cluster_size column of numbers)") from None
            if h is not None:
                held.append(h)
    scored = score(held)
    result["forecast_error"] = summarise(scored) if scored else None
    if scored:
        write_forecast_error(scored, result["forecast_error"], out)

    # SI Fig. S5: the N_t collapse
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    by_nt = _colour_by([r.record.n_tracers for r in data])
    seen_nt: set[int] = set()
    for run in data:
        lower = run.s_L_lower
        if lower is None:
            continue
        colour = by_nt[run.record.n_tracers]
        label = f"N_t = {run.record.n_tracers}" if run.record.n_tracers not in seen_nt else None
        if scatter(axes[0], run, run.record.lp_over_lc, 1 + lower, colour, label):
            seen_nt.add(run.record.n_tracers)
        scatter(axes[1], run, run.record.lp_over_lc, lower / max(run.record.n_tracers, 1),
                colour, None)
    axes[0].set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c", ylabel="⟨s⟩_L")
    axes[1].set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c",
                ylabel="(⟨s⟩_L − 1) / N_t")
    _legend(axes[0])
    fig.savefig(out / "collapse_n_tracers.png", dpi=120)
    plt.close(fig)

    # ⟨r⟩(t)/R for the shortest and the longest filament
    fig, ax = plt.subplots(figsize=(5.6, 4.2), layout="constrained")
    with_series = [r for r in data if r.timeseries is not None and r.record.t_star]
    picked = []
    if with_series:
        lengths = sorted({r.record.n_beads for r in with_series})
        for n in dict.fromkeys((lengths[0], lengths[-1])):
            mine = [r for r in with_series if r.record.n_beads == n]
            picked.append(max(mine, key=lambda r: r.record.n_frames))
    for each in picked:
        assert each.timeseries is not None and each.record.t_star
        ts = _series(each.timeseries)
        radius = (each.record.arena_diameter_m or 1.0) / 2
        ax.plot(ts["t"] / each.record.t_star, ts["mean_radius_m"] / radius, lw=0.8,
                color=by_n[each.record.n_beads],
                label=f"N = {each.record.n_beads}, ℓ_p/ℓ_c = {each.record.lp_over_lc or 0:.2f}")
    ax.axhline(2 / 3, color="0.5", ls="--", lw=1, label="uniform: 2/3")
    ax.set(xlabel="t / t*", ylabel="⟨r⟩ / R", title="centralisation")
    _legend(ax)
    fig.savefig(out / "mean_radius.png", dpi=120)
    plt.close(fig)
    result["mean_radius"] = [{"name": r.name, "n_beads": r.record.n_beads,
                              "r_start_over_R": _ratio(r.record.mean_radius_start_m, r),
                              "r_end_over_R": _ratio(r.record.mean_radius_end_m, r)}
                             for r in picked]

    # P(s) in three windows for one run
    with_psd = [r for r in runs if r.summary and r.summary.get("psd")]
    shown: Run | None = next((r for r in with_psd if r.name == chosen), None) if chosen \
        else None
    if chosen and shown is None:
        raise FiguresError(f"--run {chosen}: no such run with P(s) among the inputs")
    if shown is None and with_psd:
        shown = max(with_psd, key=lambda r: r.record.n_frames)
    fig, ax = plt.subplots(figsize=(5.6, 4.2), layout="constrained")
    windows: dict[str, Any] = {}
    if shown is not None:
        t_star = shown.record.t_star or 1.0
        for k, window in enumerate(WINDOWS):
            entry = (shown.summary or {}).get("psd", {}).get(window)
            if not entry or not entry.get("counts"):
                windows[window] = None
                continue
            counts = np.asarray(entry["counts"], dtype=np.float64)
            size = np.nonzero(counts)[0]
            size = size[size > 0]
            pdf = counts[size] / counts[1:].sum()
            span = f"{entry['t_from_s'] / t_star:.3g}–{entry['t_to_s'] / t_star:.3g} t*"
            ax.loglog(size, pdf, "o", ms=3, color=f"C{k}", label=f"{window} ({span})")
            fit = entry.get("fit")
            if fit:
                s = np.arange(1, size.max() + 1, dtype=np.float64)
                shape = np.exp(-fit["gamma"] * np.log(s) - fit["inv_s_star"] * s)
                scale = pdf.sum() / shape[size - 1].sum()  # the fit's own normalisation
                ax.loglog(s, scale * shape, "-", color=f"C{k}", lw=0.8)
            windows[window] = {"t_from_over_t_star": entry["t_from_s"] / t_star,
                               "t_to_over_t_star": entry["t_to_s"] / t_star,
                               "fit": fit}
        ax.set_title(f"P(s): {shown.name}", fontsize=9)
    ax.set(xlabel="cluster size s", ylabel="P(s)")
    _legend(ax)
    fig.savefig(out / "psd_windows.png", dpi=120)
    plt.close(fig)
    result["psd_windows"] = {"run": shown.name if shown else None, "windows": windows}

    table = table_s2(runs)
    _write_table_s2(table, out)
    result["table_s2"] = table
    result = json.loads(json.dumps(_finite(result)))
    (out / "figures.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def _legend(ax: Any) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)


def _ratio(value: float | None, run: Run) -> float | None:
    if value is None or not run.record.arena_diameter_m:
        return None
    return value / (run.record.arena_diameter_m / 2)


def _saturated_with(runs: list[Run], *names: str) -> list[Run]:
    """The saturated runs whose record has every one of these fields."""
    return [r for r in runs if r.record.saturated
            and all(getattr(r.record, name) is not None for name in names)]


def _arrays(runs: list[Run], x: str, y: str, *, offset: float = 0.0) -> tuple[np.ndarray, ...]:
    """x and y of the saturated runs that have both (y + ``offset``)."""
    picked = _saturated_with(runs, x, y)
    return (np.array([getattr(r.record, x) for r in picked], dtype=np.float64),
            np.array([getattr(r.record, y) + offset for r in picked], dtype=np.float64))


def _finite(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def figures(paths: list[Path], out: Path, *, force: bool = False,
            run: str | None = None) -> dict[str, Any]:
    """Read the inputs and draw everything into ``out`` (refused if it exists, unless
    ``force``); returns figures.json."""
    from bags.writer import prepare_output, refuse_existing

    keep = tuple(paths)
    refuse_existing(out, force=force, keep=keep, kind="folder", marker="figures.json")
    resolved = [p.resolve() for p in paths]
    if len(set(resolved)) < len(resolved):
        raise FiguresError("an input is named twice: its runs would count twice in the fits")
    bag_of = {p: _bag_of(p / "summary.json") if (p / "summary.json").is_file() else None
              for p in resolved}  # each report's bag, read once
    for path, inside in ((p, q) for p in resolved for q in resolved if p != q):
        if _is_sweep(inside) and inside in path.parents:
            raise FiguresError(f"{path} is a run of the sweep {inside}, which is an input too: "
                               "its run would count twice in the fits")
        if bag_of[path] is not None and bag_of[path] == inside:
            raise FiguresError(f"{path} is the reprocess output of the bag {inside}, which is "
                               "an input too: the run would count twice in the fits")
    reports: dict[Path, Path] = {}
    for path in resolved:  # a report copied under another name is the same run
        bag = bag_of[path]
        if bag is not None and bag in reports:
            raise FiguresError(f"{reports[bag]} and {path} are reports of the same bag {bag}: "
                               "its run would count twice in the fits")
        if bag is not None:
            reports[bag] = path
    work = Path(tempfile.mkdtemp(prefix="figures-"))
    try:
        runs = load_runs(paths, work=work)
        staging = work / "out"
        staging.mkdir()
        result = draw(runs, staging, chosen=run, inputs=[str(p) for p in paths])
        prepare_output(out, force=force, keep=keep, kind="folder", marker="figures.json")
        shutil.copytree(staging, out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return result
