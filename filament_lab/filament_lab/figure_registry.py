"""The figures of ``filament-lab figures`` as a registry: one small function per figure.

Each entry of :data:`FIGURES` takes the :class:`Inputs` (the runs, their points, the
companions and readings, the output folder) and the ``figures.json`` built so far, draws or
writes its files, and returns its part of ``figures.json`` under its key.
:func:`filament_lab.figures.draw` is the loop over them. A new figure is a function here and a
row in :data:`FIGURES`.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_analysis.forecast import MasterCurve
from filament_lab_bags.errors import FilamentLabError

from . import figure_plots, measure
from .forecast_error import held_out_run, score, summarise
from .forecast_error import write as write_forecast_error

__all__ = ["FIGURES", "FiguresError", "Inputs"]


class FiguresError(FilamentLabError):
    """An input is not a sweep, a report or a bag, or nothing can be drawn."""


@dataclass
class Inputs:
    """What every figure reads.

    Attributes:
        runs: Every run of the inputs (``figures.Run``).
        used: The runs drawn (saturated, or run to their sweep's cap, or all with
            ``include_unsaturated``).
        points: ``used`` grouped into points of one set of parameters (their seeds).
        out: The output folder (exists).
        kinematics: Finely sampled reruns standing in for the runs' own t* readings.
        readings: Runs read under the paper's other windows of W and link rules.
        chosen: The run whose P(s) windows are drawn (None: the longest).
        include_unsaturated: Unsaturated runs drawn as open markers.
    """

    runs: list[Any]
    used: list[Any]
    points: list[Any]
    out: Path
    kinematics: list[Any] = field(default_factory=list)
    readings: list[Any] = field(default_factory=list)
    chosen: str | None = None
    include_unsaturated: bool = False

    @cached_property
    def companions(self) -> dict[Any, Any]:
        """The kinematics reruns by the run they stand in for."""
        return measure.companions_of(self.kinematics)

    @cached_property
    def curve(self) -> dict[str, Any]:
        """The simulations' master curve (measure.master_curve)."""
        return measure.master_curve(self.points)

    @cached_property
    def model(self) -> dict[str, Any]:
        """The sweeping model's exponent under each W convention."""
        return measure.sweeping_model(self.points)


def master_curve(inputs: Inputs, result: dict[str, Any]) -> dict[str, Any] | None:
    """Fig. 4: ⟨s̃⟩_L against W/D with the fitted power law, W² and the sweeping model."""
    curve, fit = inputs.curve, inputs.curve.get("fit")
    figure_plots.draw_master_curve(inputs.points, curve, inputs.model, inputs.out)
    return None if fit is None else {
        "quantity": "s_norm_L", "reading": curve["reading"],
        "W_exponent": fit["exponent"], "W_exponent_err": fit["exponent_err"],
        "W_exponent_ci95": fit["exponent_ci95"],
        "W_exponent_ci95_bootstrap": fit["exponent_ci95_bootstrap"],
        "prefactor": fit["prefactor"], "n_runs": fit["n"], "n_points": fit["n_points"],
        "r2": fit["r2"], "W_over_D_range": curve["W_over_D_range"],
        "s_L": curve["fit_s_L"], "lower_half": curve.get("fit_lower_half"),
        "upper_half": curve.get("fit_upper_half"), "split_W_over_D": curve.get("split_W_over_D")}


def sweeping_model(inputs: Inputs, result: dict[str, Any]) -> dict[str, Any] | None:
    """The sweeping model's ⟨s̃⟩_L ∝ (W/L)^b under each W convention (drawn in Fig. 4)."""
    main = inputs.model.get("W=2w+1")
    return None if not main else {
        "quantity": "s_norm_L", "W_convention": "2w+1", "W_exponent": main["exponent"],
        "W_exponent_err": main["exponent_err"], "W_exponent_ci95": main["exponent_ci95"],
        "W_exponent_ci95_bootstrap": main["exponent_ci95_bootstrap"], "n_runs": main["n"],
        "conventions": {k: v for k, v in inputs.model.items() if k.startswith("W=")}}


def fig3(inputs: Inputs, result: dict[str, Any]) -> Any:
    """Fig. 3: ⟨s̃⟩_L against ℓ_p/ℓ_c, one colour per N."""
    figure_plots.draw_fig3(inputs.points, inputs.out,
                           include_unsaturated=inputs.include_unsaturated)
    return measure.fig3(inputs.points)


def orderings(inputs: Inputs, result: dict[str, Any]) -> Any:
    """"More flexible / longer collect more": neighbouring points compared."""
    return measure.orderings(inputs.points)


def t_star(inputs: Inputs, result: dict[str, Any]) -> Any:
    """t* under each reading, per run and per system."""
    return measure.t_star(inputs.points, inputs.companions)


def tau_over_t_star(inputs: Inputs, result: dict[str, Any]) -> Any:
    """τ/t* against ℓ_p/ℓ_c and ℓ_c/D under each reading of τ and t*."""
    value = measure.tau_over_t_star(inputs.points, inputs.companions)
    figure_plots.draw_tau_over_t_star(inputs.points, value, inputs.out)
    return value


def mean_radius(inputs: Inputs, result: dict[str, Any]) -> Any:
    """⟨r⟩(t)/R of every saturated run, with the uniform start and full centralisation."""
    value = measure.mean_radius(inputs.points)
    figure_plots.draw_mean_radius(inputs.points, value, inputs.out)
    return value


def collapse(inputs: Inputs, result: dict[str, Any]) -> Any:
    """SI Fig. S5: s_L and ⟨s̃⟩_L against ℓ_p/ℓ_c, one colour per N_t."""
    figure_plots.draw_collapse(inputs.points, inputs.out)
    return measure.collapse(inputs.points)


def unsaturated(inputs: Inputs, result: dict[str, Any]) -> Any:
    """The points that did not saturate: the level reached, and the extrapolation."""
    return measure.unsaturated(inputs.points)


def master_curve_by_W_window(inputs: Inputs, result: dict[str, Any]) -> Any:
    """The master curve's exponent with W read under each of the paper's windows."""
    sweeps = {Path(r.source).name for r in inputs.kinematics}
    w_readings: dict[str, dict[str, Any]] = {}
    for reading in inputs.readings:
        if reading.sweep in sweeps:
            w_readings.setdefault(reading.name, {})[reading.reading] = reading.summary
    return measure.master_curve_by_window(inputs.points, w_readings,
                                          {r.name: r for r in inputs.kinematics})


def table_s2(inputs: Inputs, result: dict[str, Any]) -> Any:
    """Table S2: the P(s) exponents per window, system and link factor (CSV and Markdown)."""
    links = (r for r in inputs.readings if r.reading.startswith("link_"))
    table = measure.table_s2(inputs.points, [*inputs.kinematics, *links])
    _write_table_s2(table, inputs.out)
    return table


def forecast_error(inputs: Inputs, result: dict[str, Any]) -> Any:
    """The packaged master curve (``master_curve.json``) and the live forecast's error,
    leave-one-point-out, against the elapsed t/t*."""
    data = [r for r in inputs.used if r.record.system != "toy"]
    fitted = [r for r in data if r.record.saturated and r.record.W_over_D and r.record.s_norm_L]
    master = MasterCurve.fit(np.array([r.record.W_over_D for r in fitted], float),
                             np.array([r.record.s_norm_L for r in fitted], float),
                             n_tracers=np.array([r.record.n_tracers for r in fitted], float))
    if master is not None:
        (inputs.out / "master_curve.json").write_text(
            json.dumps(measure.finite(master.to_dict()), indent=1, ensure_ascii=False) + "\n",
            encoding="utf-8")
    point_of = {id(r): p.label for p in inputs.points for r in p.runs}
    held = []
    for r in data:
        if r.summary and r.timeseries:
            try:
                h = held_out_run(r.name, r.summary, r.timeseries, point=point_of[id(r)])
            except (ValueError, KeyError, TypeError):
                raise FiguresError(f"{r.timeseries}: not a timeseries.csv as reprocess "
                                       "writes it (a t and a mean_cluster_size column of "
                                       "numbers)") from None
            if h is not None:
                held.append(h)
    scored = score(held)
    value = summarise(scored) if scored else None
    if value is not None:
        write_forecast_error(scored, value, inputs.out)
    return value


def psd_windows(inputs: Inputs, result: dict[str, Any]) -> dict[str, Any]:
    """P(s) in the paper's three windows for one run (``--run``, else the longest)."""
    with_psd = [r for r in inputs.used if r.summary and r.summary.get("psd")]
    shown = next((r for r in with_psd if r.name == inputs.chosen), None) \
        if inputs.chosen else None
    if inputs.chosen and shown is None:
        raise FiguresError(f"--run {inputs.chosen}: no such run with P(s) among the inputs")
    if shown is None and with_psd:
        shown = max(with_psd, key=lambda r: r.record.n_frames)
    return {"run": shown.name if shown else None,
            "windows": figure_plots.draw_psd_windows(shown, inputs.out)}


#: Every figure, in the order of figures.json: (key, function).
FIGURES: tuple[tuple[str, Callable[[Inputs, dict[str, Any]], Any]], ...] = (
    ("master_curve", master_curve), ("sweeping_model", sweeping_model), ("fig3", fig3),
    ("orderings", orderings), ("t_star", t_star), ("tau_over_t_star", tau_over_t_star),
    ("mean_radius", mean_radius), ("collapse", collapse), ("unsaturated", unsaturated),
    ("master_curve_by_W_window", master_curve_by_W_window), ("table_s2", table_s2),
    ("forecast_error", forecast_error), ("psd_windows", psd_windows),
)

_WINDOW_LABELS = {"start": "0 t*", "15 t*": "≈ 15 t*", "late": "late (last fifth)"}


def _write_table_s2(table: dict[str, Any], out: Path) -> None:
    """``table_s2.csv`` and ``.md``: per system and link factor, the mean over runs of each
    run's exponent −γ with the runs' standard deviation, and the pooled counts' fit."""
    from .measure import S2_WINDOWS

    labels = _WINDOW_LABELS
    with (out / "table_s2.csv").open("w", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(["group", "window", "n_runs", "mean_exponent", "sd_exponent",
                         "pooled_exponent"])
        for group, entry in table.items():
            for window in S2_WINDOWS:
                cell = entry[window]
                per, pooled = cell["per_run"], cell["pooled"]
                writer.writerow([group, labels[window], per["n"], _g(per["mean"]),
                                 _g(per["sd"]), _g(pooled and pooled["exponent"])])
    lines = ["P(s) ∝ s^(−γ) e^(−s/s*): the exponent −γ per window (.tex lines 1023–1030), the "
             "mean over runs ± the runs' standard deviation (runs), and [the fit to the runs' "
             "pooled counts]", "",
             "| group | " + " | ".join(labels[w] for w in S2_WINDOWS) + " |",
             "|---|" + "---|" * len(S2_WINDOWS)]
    for group, entry in table.items():
        cells = []
        for window in S2_WINDOWS:
            per, pooled = entry[window]["per_run"], entry[window]["pooled"]
            text = "—" if per["mean"] is None else (
                f"{per['mean']:.2f}" + (f" ± {per['sd']:.2f}" if per["sd"] is not None else "")
                + f" ({per['n']})")
            if pooled:
                text += f" [{pooled['exponent']:.2f}]"
            cells.append(text)
        lines.append(f"| {group} | " + " | ".join(cells) + " |")
    (out / "table_s2.md").write_text("\n".join(lines) + "\n", encoding="utf-8")


def _g(value: Any) -> str:
    return "" if value is None else f"{value:.4g}"
