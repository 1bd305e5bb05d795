"""Figures of a reprocessed experiment: one PNG per paper panel and an HTML page of them all."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .distribution import PowerLawCutoff, size_pdf
from .growth import saturating, smoluchowski

FIGURES = {
    "cluster_size_distribution.png":
        "P(s) in the paper's three windows, with s^(−γ) e^(−s/s*) fits",
    "mean_cluster_size.png": "⟨s⟩(t) with the fit 1 + s_L (1 − e^(−k_eff t))",
    "smoluchowski.png": "Clusters of sizes 1–4 at early times, constant-kernel Smoluchowski fit",
    "mean_radius.png": "⟨r⟩(t) against the uniform and fully centralised references",
    "tangent_correlation.png": "Tangent–tangent correlation along the contour and exp(−s/ℓ_p)",
    "sweep_width.png": "Distribution of the sweep width W over windows, with its median",
}


def write_report(out: Path, ts: dict[str, np.ndarray], summary: dict[str, Any],
                 details: dict[str, Any]) -> list[Path]:
    """Write the PNGs and ``report.html`` into ``out``; returns the paths written."""
    t = ts["t"]
    paths = []
    for name, draw in (
        ("cluster_size_distribution.png", lambda ax: _psd(ax, summary, details)),
        ("mean_cluster_size.png", lambda ax: _growth(ax, t, ts, summary)),
        ("smoluchowski.png", lambda ax: _smoluchowski(ax, t, ts, summary)),
        ("mean_radius.png", lambda ax: _radius(ax, t, ts, summary)),
        ("tangent_correlation.png", lambda ax: _tangent(ax, summary, details)),
        ("sweep_width.png", lambda ax: _sweep(ax, summary, details)),
    ):
        fig, ax = plt.subplots(figsize=(5.2, 3.8), layout="constrained")
        draw(ax)
        fig.savefig(out / name, dpi=110)
        plt.close(fig)
        paths.append(out / name)
    paths.append(_html(out, summary))
    return paths


def _time(t: np.ndarray, summary: dict[str, Any]) -> tuple[np.ndarray, str]:
    """The time axis: t/t* where t* is known (the paper's axes), else seconds."""
    t_star = summary.get("t_star")
    if t_star:
        reading = summary.get("t_star_reading")
        return t / t_star, f"t / t*   (t* = {t_star:.3g} s, {reading} reading)"
    return t, "t (s)   (no t*: the filament has not moved)"


def _nothing(ax: Any, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")
    ax.set_xticks([])
    ax.set_yticks([])


def _psd(ax: Any, summary: dict[str, Any], details: dict[str, Any]) -> None:
    drawn = False
    for (name, window), colour in zip(details["psd_windows"].items(), ("C0", "C1", "C3")):
        if window is None:
            continue
        s, p = size_pdf(window["counts"])
        if not len(s):
            continue
        ax.loglog(s, p, "o", ms=4, color=colour, label=name)
        fit = (summary["psd"].get(name) or {}).get("fit")
        if fit is not None:
            model = PowerLawCutoff(fit["gamma"], 0, fit["inv_s_star"], 0, 0, 0)
            grid = np.geomspace(1, s.max(), 60)
            curve = model(grid)
            curve *= p[0] / model(np.array([s[0]]))[0]
            ax.loglog(grid, curve, "-", color=colour, lw=1,
                      label=f"γ = {fit['gamma']:.2f}")
        drawn = True
    if not drawn:
        _nothing(ax, "no tracers")
        return
    ax.set_xlabel("cluster size s")
    ax.set_ylabel("P(s)")
    ax.legend(fontsize=7)


def _growth(ax: Any, t: np.ndarray, ts: dict[str, np.ndarray], summary: dict[str, Any]) -> None:
    if not np.isfinite(ts["mean_cluster_size"]).any():
        _nothing(ax, "no tracers")
        return
    x, label = _time(t, summary)
    ax.plot(x, ts["mean_cluster_size"], lw=0.8, label="⟨s⟩")
    fit = summary.get("growth") or {}
    if fit.get("s_L") is not None:
        curve = saturating(t - t[0], fit["s_L"], fit["k_eff"], fit["s_0"])
        if fit["saturated"]:
            ax.plot(x, curve, "k--", lw=1, label=f"s_L = {fit['s_L']:.2f} ± {fit['s_L_err']:.2g}, "
                    f"1/k_eff = {1 / fit['k_eff']:.3g} s")
        else:
            ax.plot(x, curve, ":", color="0.5", lw=1,
                    label=f"not saturated: the fit's s_L = {fit['s_L']:.2f} is an extrapolation")
    observed = summary.get("s_L_observed")
    if observed is not None and not fit.get("saturated"):
        ax.axhline(1 + observed, color="C3", lw=0.8, ls="-.",
                   label=f"level reached (last tenth): ⟨s⟩ − 1 = {observed:.3g}")
    ax.set_xlabel(label)
    ax.set_ylabel("⟨s⟩")
    ax.legend(fontsize=7)


def _smoluchowski(ax: Any, t: np.ndarray, ts: dict[str, np.ndarray],
                  summary: dict[str, Any]) -> None:
    fit = summary["smoluchowski"]
    if fit is None:
        reason = (summary.get("left_out") or {}).get("Smoluchowski", "no growth")
        _nothing(ax, "no Smoluchowski fit:\n" + _wrap(reason))
        return
    early = t <= fit["t_max_s"]
    x, label = _time(t, summary)
    for n in range(1, 5):
        ax.plot(x[early], ts[f"n_s{n}"][early], ".", ms=3, color=f"C{n}", label=f"s_{n} measured")
        ax.plot(x[early], smoluchowski(t[early], n, fit["n_tot"], fit["tau_s"], fit["t0_s"]),
                "-", color=f"C{n}", lw=1, label=f"s_{n} constant-kernel fit")
    ax.set_yscale("log")
    ax.set_ylim(bottom=0.5)
    ax.set_xlabel(label)
    ax.set_ylabel("number of clusters")
    ax.set_title(f"τ_s = {fit['tau_s']:.3g} s", fontsize=8)
    ax.legend(fontsize=7)


def _radius(ax: Any, t: np.ndarray, ts: dict[str, np.ndarray], summary: dict[str, Any]) -> None:
    if not np.isfinite(ts["mean_radius_m"]).any():
        _nothing(ax, "no tracers")
        return
    x, label = _time(t, summary)
    ax.plot(x, ts["mean_radius_m"], lw=0.8, label="⟨r⟩")
    ax.axhline(summary["r_uniform_m"], color="0.5", ls="-", label="uniform 2R/3")
    ax.axhline(summary["r_centralised_m"], color="0.5", ls=":", label="centralised d_p√N_t/3")
    ax.set_xlabel(label)
    ax.set_ylabel("⟨r⟩ (m)")
    ax.legend(fontsize=7)


def _tangent(ax: Any, summary: dict[str, Any], details: dict[str, Any]) -> None:
    s, c = details["tangent_s_m"], details["tangent_correlation"]
    if len(s) < 2:
        _nothing(ax, "chain of one bead")
        return
    ax.plot(s, c, "o", ms=4, label="⟨t̂(u)·t̂(u+s)⟩")
    if summary["lp_m"] is not None:
        ax.plot(s, np.exp(-s / summary["lp_m"]), "k--", lw=1,
                label=f"ℓ_p = {summary['lp_m']:.3g} m, ℓ_p/ℓ_c = {summary['lp_over_lc']:.2f}")
    elif (summary.get("left_out") or {}).get("ℓ_p"):
        ax.set_title("ℓ_p withheld: " + _wrap(summary["left_out"]["ℓ_p"]), fontsize=7)
    ax.set_xlabel("s (m)")
    ax.set_ylabel("tangent correlation")
    ax.legend(fontsize=7)


def _sweep(ax: Any, summary: dict[str, Any], details: dict[str, Any]) -> None:
    widths = details["W_distribution_m"]
    withheld = (summary.get("left_out") or {}).get("W")
    if withheld:
        _nothing(ax, "W withheld:\n" + _wrap(withheld))
        return
    if not len(widths):
        _nothing(ax, "W undefined: the filament never travelled one contour length")
        return
    ax.hist(widths, bins=min(30, max(5, len(widths) // 3)), color="C2")
    ax.axvline(summary["W_m"], color="r", label=f"median W = {summary['W_m']:.3g} m")
    ax.set_xlabel("W (m)")
    ax.set_ylabel("windows")
    ax.legend(fontsize=7)


#: The report's table: summary key, unit, what it is (the paper's names).
TABLE = (
    ("s_L", "", "⟨s⟩_L − 1, the plateau of Eq. 1's fit (null unless ⟨s⟩(t) has saturated)"),
    ("s_L_observed", "", "⟨s⟩ − 1 over the last tenth of the run: the level reached"),
    ("s_norm_L", "", "⟨s̃⟩_L = s_L / N_t"),
    ("s_L_forecast", "", "forecast of s_L (its 95 % interval beside it)"),
    ("k_eff", "1/s", "k_eff = k_a + k_f of Eq. 1"),
    ("tau_over_t_star", "", "τ/t* = 1/(k_eff t*)"),
    ("t_star", "s", "t*, one passage of the centre of mass across the arena"),
    ("t_star_reading", "", "which t* reading gave t*"),
    ("lp_m", "m", "ℓ_p, decay length of the tangent correlation"),
    ("lp_over_lc", "", "ℓ_p/ℓ_c"),
    ("lc_m", "m", "ℓ_c, contour length"),
    ("W_m", "m", "W, median sweep width"),
    ("W_over_D", "", "W/D"),
    ("n_frames", "", "frames"),
    ("duration_s", "s", "duration"),
)


def _html(out: Path, summary: dict[str, Any]) -> Path:
    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(_value(summary, k))}</td>"
        f"<td>{html.escape(unit)}</td><td>{html.escape(what)}</td></tr>"
        for k, unit, what in TABLE
    )
    notes = "".join(f"<li>{html.escape(w)}</li>" for w in summary.get("warnings") or ())
    left = "".join(f"<li><b>{html.escape(k)}</b>: {html.escape(v)}</li>"
                   for k, v in (summary.get("left_out") or {}).items())
    figures = "".join(
        f'<figure><img src="{name}" alt="{html.escape(caption)}"><figcaption>'
        f"{html.escape(caption)}</figcaption></figure>"
        for name, caption in FIGURES.items()
    )
    page = (
        "<!doctype html><meta charset=utf-8><title>filament-lab report</title>"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto}"
        "figure{display:inline-block;width:48%;margin:0.5%}img{width:100%}"
        "th{text-align:left;padding-right:1em}td{padding-right:1em}</style>"
        f"<h1>filament-lab report: {html.escape(str(summary.get('system')))}</h1>"
        "<table><tr><th>quantity</th><th>value</th><th>unit</th><th>meaning</th></tr>"
        f"{rows}</table>"
        + (f"<h2>Warnings</h2><ul>{notes}</ul>" if notes else "")
        + (f"<h2>Left out, and why</h2><ul>{left}</ul>" if left else "")
        + f"{figures}<details><summary>summary.json</summary><pre>"
        f"{html.escape(json.dumps(summary, indent=1))}</pre></details>"
    )
    path = out / "report.html"
    path.write_text(page)
    return path


def _value(summary: dict[str, Any], key: str) -> str:
    value = summary.get(key)
    low, high = summary.get("s_L_forecast_low"), summary.get("s_L_forecast_high")
    if key == "s_L_forecast" and value is not None and (low is not None or high is not None):
        # No high end: the level already reached lies above the whole interval (summary.py).
        top = "none, the level reached lies above it" if high is None else f"{high:.3g}"
        bottom = "—" if low is None else f"{low:.3g}"
        return f"{value:.4g} (95 %: {bottom} … {top})"
    if key == "s_L" and value is None and summary.get("s_L_observed") is not None:
        return "— (not saturated; the level reached is s_L_observed)"
    return _fmt(value)


def _wrap(text: str, width: int = 60) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


def _fmt(value: Any) -> str:
    if value is None:
        return "— (cannot be computed from this recording)"
    return f"{value:.4g}" if isinstance(value, float) else str(value)
