"""The figures of ``filament-lab figures``, one function each, drawn from the numbers of
:mod:`filament_lab.measure` so that a plot and ``figures.json`` cannot disagree.

Every colour and symbol has a legend entry; a point is the mean over its seeds with the
seeds' standard deviation as its error bar (none with one seed); a title says what is plotted,
not what it means.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .results import Point

__all__ = ["draw_collapse", "draw_fig3", "draw_master_curve", "draw_mean_radius",
           "draw_psd_windows", "draw_tau_over_t_star"]

PAPER_TAU_OVER_T_STAR = 35.0
SYSTEM_NAMES = {"sim": "simulation", "robot": "robots", "worm": "worms", "toy": "sweeping model"}
MARKERS = {"sim": "o", "robot": "s", "worm": "^", "toy": "D"}


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _mean_sd(values: np.ndarray) -> tuple[float | None, float]:
    if not len(values):
        return None, 0.0
    return float(values.mean()), float(values.std(ddof=1)) if len(values) > 1 else 0.0


def _colours(points: list[Point], name: str) -> dict[str, str]:
    values = sorted({p.get(name) or "" for p in points}, key=lambda v: float(v or 0))
    return {v: f"C{i % 10}" for i, v in enumerate(values)}


def _open_marker_entry(ax: Any) -> None:
    ax.scatter([], [], marker="o", facecolors="none", edgecolors="0.3",
               label="open: not saturated (level reached)")


def _legend(ax: Any, **kwargs: Any) -> None:
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, **kwargs)


def _point_xy(point: Point, x: str, y: str, *, saturated: bool) -> tuple[Any, ...]:
    runs = [r for r in point.runs if r.record.saturated == saturated]
    xs = np.array([getattr(r.record, x) for r in runs if getattr(r.record, x) is not None
                   and _y(r, y) is not None], dtype=float)
    ys = np.array([_y(r, y) for r in runs if getattr(r.record, x) is not None
                   and _y(r, y) is not None], dtype=float)
    return (*_mean_sd(xs), *_mean_sd(ys), len(ys))


def _y(run: Any, name: str) -> float | None:
    if name == "s_norm_level":  # the level reached over N_t: unsaturated runs' y
        from .measure import _observed

        level = _observed(run)
        return level / run.record.n_tracers if level and run.record.n_tracers else None
    return getattr(run.record, name)


def _errorbar(ax: Any, xy: tuple[Any, ...], *, colour: str, marker: str, filled: bool,
              label: str | None) -> bool:
    x, dx, y, dy, n = xy
    if x is None or y is None or not (x > 0 and y > 0):
        return False
    ax.errorbar([x], [y], xerr=[dx] if dx else None, yerr=[dy] if dy else None, fmt=marker,
                color=colour, mfc=colour if filled else "none", ms=6, capsize=2, lw=1,
                label=label)
    return True


def _by_length(ax: Any, sim: list[Point], x: str, label: str) -> dict[str, str]:
    """⟨s̃⟩_L of the saturated seeds of each point against ``x``, one colour per N and one
    legend entry each (``label`` formatted with N); returns the colours."""
    colour = _colours(sim, "n_beads")
    labelled: set[str] = set()
    for point in sim:
        n = point.get("n_beads") or ""
        if _errorbar(ax, _point_xy(point, x, "s_norm_L", saturated=True), colour=colour[n],
                     marker="o", filled=True, label=None if n in labelled else label.format(n)):
            labelled.add(n)
    return colour


def draw_fig3(points: list[Point], out: Path, *, include_unsaturated: bool) -> None:
    """⟨s̃⟩_L = s_L / N_t against ℓ_p/ℓ_c, one colour per N (Fig. 3 F)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.8, 4.4), layout="constrained")
    sim = [p for p in points if p.runs[0].record.system != "toy"]
    colour = _by_length(ax, sim, "lp_over_lc", "N = {} (mean ± sd over seeds)")
    for point in sim if include_unsaturated else ():
        _errorbar(ax, _point_xy(point, "lp_over_lc", "s_norm_level", saturated=False),
                  colour=colour[point.get("n_beads") or ""], marker="o", filled=False,
                  label=None)
    if include_unsaturated:
        _open_marker_entry(ax)
    ax.set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c",
           ylabel="⟨s̃⟩_L = s_L / N_t  (s_L from Eq. 1)",
           title="⟨s̃⟩_L against ℓ_p/ℓ_c, simulated runs at D = 50 σ")
    _legend(ax)
    fig.savefig(out / "fig3_s_norm_vs_lp.png", dpi=120)
    plt.close(fig)


def draw_tau_over_t_star(points: list[Point], table: dict[str, Any], out: Path) -> None:
    """τ/t* against ℓ_p/ℓ_c under each τ reading, t* as the paper's passage, with 35."""
    plt = _plt()
    from .measure import TAU_READINGS

    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), layout="constrained")
    sim = [p for p in points if p.runs[0].record.system != "toy"]
    lp = {p.label: _point_xy(p, "lp_over_lc", "lc_over_D", saturated=True)[0]
          or _point_xy(p, "lp_over_lc", "lc_over_D", saturated=False)[0] for p in sim}
    lc = {p.label: p.runs[0].record.lc_over_D for p in sim}
    styles = dict(zip(TAU_READINGS, ("o", "s", "^", "D")))
    names = {"eq1_free": "τ: Eq. 1, start fitted", "eq1_forced": "τ: Eq. 1 through ⟨s(0)⟩ = 1",
             "n_clusters": "τ: N_c relaxation", "weight_average": "τ: weight average"}
    for k, tau_name in enumerate(TAU_READINGS):
        entry = table.get(f"{tau_name}/passage", {})
        for ax, xs in zip(axes, (lp, lc)):
            x, y, e = [], [], []
            for row in entry.get("points", []):
                if row["mean"] is not None and xs.get(row["point"]):
                    x.append(xs[row["point"]])
                    y.append(row["mean"])
                    e.append(row["sd"] or 0)
            if x:
                ax.errorbar(x, y, yerr=e, fmt=styles[tau_name], color=f"C{k}", ms=5,
                            capsize=2, lw=0, elinewidth=1, label=names[tau_name])
    for ax, xlabel in zip(axes, ("ℓ_p / ℓ_c", "ℓ_c / D")):
        ax.axhline(PAPER_TAU_OVER_T_STAR, color="0.5", ls="--", lw=1,
                   label="paper: τ/t* ≈ 35 (.tex line 149)")
        ax.set(xscale="log", yscale="log", xlabel=xlabel,
               ylabel="τ / t*  (t*: median wall-to-wall passage)")
        _legend(ax)
    fig.suptitle("τ/t* per point (mean ± sd over seeds) under four readings of τ", fontsize=10)
    fig.savefig(out / "tau_over_t_star.png", dpi=120)
    plt.close(fig)


def draw_master_curve(points: list[Point], curve: dict[str, Any], model: dict[str, Any],
                      out: Path) -> None:
    """⟨s̃⟩_L against W/D: the simulator's points and fit, the sweeping model, W²."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.8, 4.4), layout="constrained")
    sim = [p for p in points if p.runs[0].record.system != "toy"]
    toy = [p for p in points if p.runs[0].record.system == "toy"]
    _by_length(ax, sim, "W_over_D", "simulation, N = {}")
    shown = False
    for point in toy:
        if _errorbar(ax, _point_xy(point, "W_over_D", "s_norm_L", saturated=True), colour="k",
                     marker="D", filled=True,
                     label=None if shown else "sweeping model, W = 2w + 1 cells"):
            shown = True
    xs = [r.record.W_over_D for p in points for r in p.runs
          if r.record.saturated and r.record.W_over_D]
    fit = (curve or {}).get("fit")
    if fit and xs:
        grid = np.geomspace(min(xs), max(xs), 50)
        low, high = fit["exponent_ci95_bootstrap"] or fit["exponent_ci95"]
        ax.plot(grid, fit["prefactor"] * grid ** fit["exponent"], "C3-", lw=1,
                label=f"simulation fit: (W/D)^{fit['exponent']:.2f} (95 %: {low:.2f}…"
                      f"{high:.2f})")
        mid = np.exp(np.mean(np.log(grid)))
        ax.plot(grid, fit["prefactor"] * mid ** fit["exponent"] * (grid / mid) ** 2, "k--",
                lw=1, label="W² (the paper's scaling argument)")
    toy_fit = (model or {}).get("W=2w+1")
    if toy_fit and toy:
        grid = np.geomspace(min(r.record.W_over_D for p in toy for r in p.runs),
                            max(r.record.W_over_D for p in toy for r in p.runs), 50)
        ax.plot(grid, toy_fit["prefactor"] * grid ** toy_fit["exponent"], "k:", lw=1,
                label=f"sweeping-model fit: (W/L)^{toy_fit['exponent']:.2f}")
    ax.set(xscale="log", yscale="log", xlabel="W / D  (W / L for the sweeping model)",
           ylabel="⟨s̃⟩_L = s_L / N_t", title="⟨s̃⟩_L against W/D (mean ± sd over seeds)")
    _legend(ax)
    fig.savefig(out / "fig4_master_curve.png", dpi=120)
    plt.close(fig)


def draw_collapse(points: list[Point], out: Path) -> None:
    """SI Fig. S5: s_L and ⟨s̃⟩_L against ℓ_p/ℓ_c, one colour per N_t."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), layout="constrained")
    sim = [p for p in points if p.runs[0].record.system != "toy"]
    colour = _colours(sim, "n_tracers")
    labelled: set[str] = set()
    for point in sim:
        nt = point.get("n_tracers") or ""
        label = None if nt in labelled else f"N_t = {nt}"
        drawn = _errorbar(axes[0], _point_xy(point, "lp_over_lc", "s_L", saturated=True),
                          colour=colour[nt], marker="o", filled=True, label=label)
        _errorbar(axes[1], _point_xy(point, "lp_over_lc", "s_norm_L", saturated=True),
                  colour=colour[nt], marker="o", filled=True, label=None)
        if drawn:
            labelled.add(nt)
    axes[0].set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c", ylabel="s_L = ⟨s⟩_L − 1",
                title=f"s_L by N_t ({len(labelled)} values of N_t)")
    axes[1].set(xscale="log", yscale="log", xlabel="ℓ_p / ℓ_c", ylabel="⟨s̃⟩_L = s_L / N_t",
                title="⟨s̃⟩_L by N_t")
    _legend(axes[0])
    fig.savefig(out / "collapse_n_tracers.png", dpi=120)
    plt.close(fig)


def draw_mean_radius(points: list[Point], radius: dict[str, Any], out: Path) -> None:
    """⟨r⟩(t)/R of every saturated simulated run against t/t*, one colour per N, with the
    measured uniform start, the paper's 2/3 and full centralisation."""
    plt = _plt()
    from .measure import series_of

    fig, ax = plt.subplots(figsize=(6.2, 4.4), layout="constrained")
    sim = [p for p in points if p.runs[0].record.system != "toy"]
    colour = _colours(sim, "n_beads")
    styles = {k: s for k, s in zip(sorted({p.get("kappa") or "" for p in sim},
                                          key=lambda v: float(v or 0)), ("-", "--", ":", "-."))}
    labelled: set[tuple[str, str]] = set()
    for point in sim:
        n, kappa = point.get("n_beads") or "", point.get("kappa") or ""
        for run in point.runs:
            ts = series_of(run)
            if not run.record.saturated or ts is None or not run.record.t_star \
                    or not run.record.arena_diameter_m:
                continue
            key = (n, kappa)
            ax.plot(ts["t"] / run.record.t_star,
                    ts["mean_radius_m"] / (run.record.arena_diameter_m / 2), lw=0.7,
                    color=colour[n], ls=styles.get(kappa, "-"),
                    label=None if key in labelled else f"N = {n}, κ = {kappa}")
            labelled.add(key)
    start = radius.get("uniform_start_measured") or {}
    if start.get("mean"):
        ax.axhline(start["mean"], color="0.3", lw=1,
                   label=f"uniform start, measured: {start['mean']:.3f}")
    ax.axhline(2 / 3, color="0.5", ls="--", lw=1, label="uniform disc: 2/3 (paper)")
    if radius.get("centralised"):
        ax.axhline(radius["centralised"], color="0.5", ls=":", lw=1,
                   label=f"full centralisation: d_p √N_t / 3R = {radius['centralised']:.2f}")
    ax.set(xscale="log", xlabel="t / t*", ylabel="⟨r⟩ / R",
           title="mean tracer distance from the centre, saturated simulated runs")
    _legend(ax, ncol=2)
    fig.savefig(out / "mean_radius.png", dpi=120)
    plt.close(fig)


def draw_psd_windows(shown: Any, out: Path) -> dict[str, Any]:
    """P(s) in the paper's three windows for one run; returns its windows for figures.json."""
    plt = _plt()
    from .measure import S2_WINDOWS

    labels = {"start": "0 t*", "15 t*": "≈ 15 t*", "late": "late (last fifth)"}
    fig, ax = plt.subplots(figsize=(5.6, 4.2), layout="constrained")
    windows: dict[str, Any] = {}
    if shown is not None:
        t_star = shown.record.t_star or 1.0
        for k, window in enumerate(S2_WINDOWS):
            entry = (shown.summary or {}).get("psd", {}).get(window)
            if not entry or not entry.get("counts"):
                windows[window] = None
                continue
            counts = np.asarray(entry["counts"], dtype=np.float64)
            size = np.nonzero(counts)[0]
            size = size[size > 0]
            pdf = counts[size] / counts[1:].sum()
            span = f"{entry['t_from_s'] / t_star:.3g}–{entry['t_to_s'] / t_star:.3g} t*"
            ax.loglog(size, pdf, "o", ms=3, color=f"C{k}", label=f"{labels[window]} ({span})")
            fit = entry.get("fit")
            if fit:
                s = np.arange(1, size.max() + 1, dtype=np.float64)
                shape = np.exp(-fit["gamma"] * np.log(s) - fit["inv_s_star"] * s)
                scale = pdf.sum() / shape[size - 1].sum()
                ax.loglog(s, scale * shape, "-", color=f"C{k}", lw=0.8,
                          label=f"fit: γ = {fit['gamma']:.2f}")
            windows[window] = {"t_from_over_t_star": entry["t_from_s"] / t_star,
                               "t_to_over_t_star": entry["t_to_s"] / t_star, "fit": fit}
        ax.set_title(f"P(s) in three windows: {shown.name}", fontsize=9)
    ax.set(xlabel="cluster size s", ylabel="P(s)")
    _legend(ax)
    fig.savefig(out / "psd_windows.png", dpi=120)
    plt.close(fig)
    return windows
