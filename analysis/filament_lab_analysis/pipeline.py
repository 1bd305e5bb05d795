"""Frames → time series and summary: the one object used online, on bags and in-process.

:class:`Pipeline` consumes :class:`~filament_lab_bags.frames.Frame` objects one at a time with
bounded work
per frame (clusters, ⟨r⟩, running tangent correlation, footprint raster, centre-of-mass travel)
and keeps only per-frame scalars and pooled cluster-size histograms of short blocks of frames,
so memory stays small for hours of data. :meth:`Pipeline.summary` performs the fits.

Live (the analysis node), the same object runs bounded: ``window_frames`` makes ℓ_p and the
pooled P(s) rolling windows, ``max_W_windows`` keeps the latest widths W, and ``max_rows``
thins the stored ⟨s⟩(t) history (every other row is dropped when it fills, and the stride
doubles), so memory stays flat however long the run.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from filament_lab_bags.contract import Arena
from filament_lab_bags.frames import Frame

from .clusters import DEFAULT_LINK_FACTOR, Clusters
from .conformation import TangentCorrelation
from .distribution import fit_power_law_cutoff
from .footprint import SweepWidth
from .forecast import MasterCurve, SizeForecast
from .growth import (
    GrowthFit,
    fit_cluster_decay,
    fit_growth,
    fit_smoluchowski,
    observed_level,
    plateau,
)
from .spatial import (
    CentreOfMassSpeed,
    ContourSpeed,
    centralised_radius_m,
    mean_radius,
    passage_times,
    uniform_radius_m,
)
from .summary import RunSummary

TIMESERIES_COLUMNS = (
    "t",
    "n_tracers",
    "n_clusters",
    "mean_cluster_size",
    "mean_radius_m",
    "max_cluster_size",
    "n_s1",
    "n_s2",
    "n_s3",
    "n_s4",
    "com_x_m",
    "com_y_m",
    "weight_mean_size",
)
PSD_WINDOWS = ("start", "15 t*", "late")
#: The late P(s) window (Table S2's "< 100 t*" row) is given only by runs of at least this many t*.
LATE_MIN_T_STAR = 50.0
BLOCK_FRAMES = 8


@dataclass
class _Block:
    t_first_s: float
    t_last_s: float
    counts: np.ndarray = field(default_factory=lambda: np.zeros(2, dtype=np.int64))

    def add(self, counts: np.ndarray) -> None:
        if len(counts) > len(self.counts):
            self.counts = np.pad(self.counts, (0, len(counts) - len(self.counts)))
        self.counts[: len(counts)] += counts


class Pipeline:
    """The paper's quantities from a stream of frames of one experiment.

    Args:
        arena: The experiment description (from /arena).
        link_factor: Cluster link rule, in tracer diameters.
        window_frames: Rolling window (frames) for ℓ_p and the pooled cluster-size counts;
            None: the whole stream, and the paper's three P(s) windows are kept (offline).
        max_W_windows: Keep only the latest this many widths W; None keeps all.
        max_rows: Thin the stored time series to at most this many rows; None keeps all.
        master_curve: The master curve for the forecast of s_L
            (:mod:`filament_lab_analysis.forecast`); None: the forecast comes from the ⟨s⟩(t)
            series alone.
        W_window: What closes a sweep-width window
            (:class:`~filament_lab_analysis.footprint.SweepWidth`): ``contour`` (the centre of
            mass has travelled ℓ_c, the default), ``crossing`` (it has travelled D), or a time
            in seconds (an interval t*).
    """

    def __init__(self, arena: Arena, *, link_factor: float = DEFAULT_LINK_FACTOR,
                 window_frames: int | None = None, max_W_windows: int | None = None,
                 max_rows: int | None = None, master_curve: MasterCurve | None = None,
                 W_window: str | float = "contour") -> None:
        self.arena = arena
        self.link_factor = link_factor
        self.window_frames = window_frames
        self.max_W_windows = max_W_windows
        self.max_rows = max_rows
        self._clusters = Clusters(arena.tracer_diameter_m, link_factor=link_factor)
        self._tangents = TangentCorrelation(arena.n_beads, window_frames=window_frames)
        if not (W_window in ("contour", "crossing")
                or (isinstance(W_window, (int, float)) and W_window > 0)):
            raise ValueError(f"W_window must be contour, crossing or a time in s, got "
                             f"{W_window!r}")
        self.W_window = W_window
        travel = arena.arena_diameter_m if W_window == "crossing" else arena.contour_length_m
        self._sweep = SweepWidth(arena.bead_diameter_m, travel,
                                 arena.arena_radius_m + arena.contour_length_m,
                                 max_windows=max_W_windows,
                                 window_s=None if isinstance(W_window, str) else float(W_window))
        self._W_end_s: deque[float] = deque(maxlen=max_W_windows)
        self.master_curve = master_curve
        self._speed = CentreOfMassSpeed()
        self._contour = ContourSpeed()
        self._passages: tuple[int, np.ndarray] | None = None
        self._rows: list[tuple[float, ...]] = []
        self._stride = 1
        self._blocks: list[tuple[float, float, np.ndarray]] = []
        self._block: _Block | None = None
        self._block_frames = 0
        self._recent_counts: deque[np.ndarray] = deque()
        self._window_counts = np.zeros(1, dtype=np.int64)
        self._t0_ns: int | None = None
        self.n_frames = 0
        self.dropped_nonfinite = 0

    def __repr__(self) -> str:
        return (f"Pipeline(arena={self.arena!r}, link_factor={self.link_factor!r}, "
                f"window_frames={self.window_frames!r}, max_W_windows={self.max_W_windows!r}, "
                f"max_rows={self.max_rows!r}, master_curve={self.master_curve!r})")

    @property
    def clusters(self) -> Clusters:
        """The clusters of the latest frame (labels per tracer, sizes)."""
        return self._clusters

    @property
    def window_size_counts(self) -> np.ndarray:
        """Cluster counts by size (index = s) pooled over the rolling window, shape (s_max + 1,).

        Only with ``window_frames``; otherwise the latest frame's counts.
        """
        return self._window_counts.copy()

    @property
    def lp_m(self) -> float | None:
        """ℓ_p over the rolling window (or the whole stream), m; None if undefined."""
        return self._tangents.lp_m

    @property
    def lp_withheld(self) -> str | None:
        """Why ℓ_p is None although the filament bends (the goodness-of-fit rule), else None."""
        return self._tangents.lp_withheld

    @property
    def W_m(self) -> float | None:
        """Median sweep width W over the kept windows, m; None before one window closes."""
        return self._sweep.median_m

    @property
    def t_star_s(self) -> float | None:
        """t* over the whole stream (s) under :attr:`t_star_reading`; None if the filament has
        not moved."""
        readings = self.t_star_readings()
        return readings[self.t_star_reading]

    @property
    def t_star_reading(self) -> str:
        """``passage`` (the paper's reading) when the centre of mass has crossed the arena at
        least twice, else ``ballistic``."""
        return "passage" if len(self._transits()) >= 2 else "ballistic"

    def _transits(self) -> np.ndarray:
        if self._passages is None or self._passages[0] != self.n_frames:
            ts = self.timeseries()
            self._passages = (self.n_frames, passage_times(
                ts["t"], np.column_stack([ts["com_x_m"], ts["com_y_m"]])))
        return self._passages[1]

    def t_star_readings(self) -> dict[str, float | None]:
        """t* (s) under each reading (:mod:`filament_lab_analysis.spatial`): ``passage``,
        ``ballistic``,
        ``contour``; None where a reading has no value."""
        transits = self._transits()
        diameter = self.arena.arena_diameter_m
        return {"passage": float(np.median(transits)) if len(transits) >= 2 else None,
                "ballistic": self._speed.t_star_s(diameter),
                "contour": self._contour.t_star_s(diameter)}

    def growth(self) -> GrowthFit | None:
        """The ⟨s⟩(t) fit over the stored (possibly thinned) time series, saturated or not
        (``GrowthFit.saturated``); None if nothing fits."""
        if not self.arena.n_tracers or len(self._rows) < 3:
            return None
        ts = self.timeseries()
        return fit_growth(ts["t"], ts["mean_cluster_size"], min_tau_s=self.t_star_s)

    def forecast(self, *, growth: GrowthFit | None | bool = True) -> SizeForecast:
        """The forecast of s_L from the master curve at the W measured so far and the ⟨s⟩(t)
        series so far (:mod:`filament_lab_analysis.forecast`).

        Args:
            growth: The series' fit when the caller has it (None: nothing fits); by default it
                is fitted here.
        """
        return self._forecast(growth, self.timeseries())

    def _forecast(self, growth: GrowthFit | None | bool,
                  ts: dict[str, np.ndarray]) -> SizeForecast:
        w = self.W_m
        return SizeForecast(self.master_curve).compute(
            W_over_D=w / self.arena.arena_diameter_m if w is not None else None,
            n_tracers=self.arena.n_tracers, t_s=ts["t"], mean_size=ts["mean_cluster_size"],
            growth=growth, t_star_s=self.t_star_s)

    def push(self, frame: Frame) -> tuple[float, ...]:
        """Analyse one frame; returns its time-series row (see ``TIMESERIES_COLUMNS``)."""
        if self._t0_ns is None:
            self._t0_ns = frame.stamp_ns
        t = (frame.stamp_ns - self._t0_ns) * 1e-9
        tracers = self._finite(frame.tracers)
        beads = self._finite(frame.beads)
        clusters = self._clusters.compute(tracers)
        counts = np.bincount(clusters.sizes) if clusters.n_clusters else np.zeros(1, np.int64)
        small = np.zeros(5, dtype=np.int64)
        small[: min(len(counts), 5)] = counts[:5]
        if len(beads):
            com = beads.mean(axis=0)
            self._tangents.push(beads)
            closed = self._sweep.n_windows
            self._sweep.push(beads, com, t)
            if self._sweep.n_windows > closed:
                self._W_end_s.append(t)
            self._speed.push(t, beads, com)
            self._contour.push(t, beads)
        else:
            com = (math.nan, math.nan)
        if self.window_frames is None:
            self._add_to_block(t, counts)
            self._window_counts = counts
        else:
            self._roll_counts(counts)
        row = (
            t,
            float(len(tracers)),
            float(clusters.n_clusters),
            clusters.mean_size,
            mean_radius(tracers),
            float(len(counts) - 1),
            *map(float, small[1:]),
            float(com[0]),
            float(com[1]),
            float(np.dot(np.arange(len(counts)) ** 2, counts)) / len(tracers)
            if len(tracers) else math.nan,
        )
        if self.n_frames % self._stride == 0:
            self._rows.append(row)
            if self.max_rows is not None and len(self._rows) >= self.max_rows:
                del self._rows[1::2]
                self._stride *= 2
        self.n_frames += 1
        return row

    def _roll_counts(self, counts: np.ndarray) -> None:
        self._recent_counts.append(counts)
        self._window_counts = _add_counts(self._window_counts, counts)
        if self.window_frames is not None and len(self._recent_counts) > self.window_frames:
            self._window_counts = _add_counts(self._window_counts, -self._recent_counts.popleft())

    def _finite(self, xy: np.ndarray) -> np.ndarray:
        xy = np.ascontiguousarray(xy, dtype=np.float64).reshape(-1, 2)
        ok = np.isfinite(xy).all(axis=1)
        if not ok.all():
            self.dropped_nonfinite += int((~ok).sum())
            xy = np.ascontiguousarray(xy[ok])
        return xy

    def _add_to_block(self, t: float, counts: np.ndarray) -> None:
        if self._block is None:
            self._block = _Block(t, t)
        self._block.t_last_s = t
        self._block.add(counts)
        self._block_frames += 1
        if self._block_frames == BLOCK_FRAMES:
            self._flush_block()

    def _flush_block(self) -> None:
        if self._block is not None:
            self._blocks.append((self._block.t_first_s, self._block.t_last_s, self._block.counts))
        self._block, self._block_frames = None, 0

    def timeseries(self) -> dict[str, np.ndarray]:
        """Per-frame columns, each shape (n_frames,): t (s since the first frame), counts, ⟨s⟩,
        ⟨r⟩ (m), the largest cluster, numbers of clusters of sizes 1…4, centre of mass (m)."""
        table = np.array(self._rows, dtype=np.float64).reshape(-1, len(TIMESERIES_COLUMNS))
        return {name: table[:, i] for i, name in enumerate(TIMESERIES_COLUMNS)}

    def psd_windows(self, t_star_s: float | None) -> dict[str, dict[str, Any] | None]:
        """Pooled cluster counts (index = size) in the paper's three P(s) windows (Table S2),
        placed in t/t*; a window the run does not cover is None (:meth:`psd_left_out`).

        start: t ≤ t*/2; "15 t*": 14.5 t* ≤ t ≤ 15.5 t*; late: the last fifth of a run of at
        least :data:`LATE_MIN_T_STAR` t*. Without t* no window can be placed. Counts are pooled
        in blocks of 8 frames; a block overlapping a window counts in it.
        """
        self._flush_block()
        out: dict[str, dict[str, Any] | None] = dict.fromkeys(PSD_WINDOWS)
        for name, span in self._psd_spans(t_star_s).items():
            picked = [c for t0, t1, c in self._blocks if t0 <= span[1] and t1 >= span[0]]
            if picked:
                size = max(len(c) for c in picked)
                counts = np.sum([np.pad(c, (0, size - len(c))) for c in picked], axis=0)
                out[name] = {"t_from_s": span[0], "t_to_s": span[1], "counts": counts}
        return out

    def psd_left_out(self, t_star_s: float | None) -> dict[str, str]:
        """Why each P(s) window the run does not cover is left out, by window name."""
        if not self._rows:
            return dict.fromkeys(PSD_WINDOWS, "no frames")
        if not t_star_s:
            return dict.fromkeys(PSD_WINDOWS, "no t* (the filament has not moved): the "
                                 "windows are placed in t/t*")
        span = self._rows[-1][0] / t_star_s
        placed = self._psd_spans(t_star_s)
        reasons = {"15 t*": f"the run lasts {span:.3g} t*, not the 15.5 t* the window needs",
                   "late": f"the run lasts {span:.3g} t*; the late window needs at least "
                           f"{LATE_MIN_T_STAR:g} t*"}
        return {name: reasons[name] for name in PSD_WINDOWS if name not in placed}

    def _psd_spans(self, t_star_s: float | None) -> dict[str, tuple[float, float]]:
        if not self._rows or not t_star_s:
            return {}
        t_end = self._rows[-1][0]
        spans = {"start": (0.0, 0.5 * t_star_s)}
        if t_end >= 15.5 * t_star_s:
            spans["15 t*"] = (14.5 * t_star_s, 15.5 * t_star_s)
        if t_end >= LATE_MIN_T_STAR * t_star_s:
            spans["late"] = (0.8 * t_end, t_end)
        return spans

    def summary(self) -> dict[str, Any]:
        """Fits and scalars of the whole stream (JSON-ready; unknowns are None)."""
        arena = self.arena
        ts = self.timeseries()
        growth = self.growth()
        windows = self.psd_windows(self.t_star_s)
        psd = {}
        for name, window in windows.items():
            fit = fit_power_law_cutoff(window["counts"]) if window else None
            psd[name] = None if window is None else {
                "t_from_s": window["t_from_s"], "t_to_s": window["t_to_s"],
                "fit": None if fit is None else fit.to_dict(),
                "counts": [int(c) for c in window["counts"]],  # clusters of size s at index s
            }
        smol, left_out = None, {f"P(s) {k}": v for k, v in self.psd_left_out(self.t_star_s).items()}
        saturated = plateau(growth)
        if saturated is None:
            left_out["Smoluchowski"] = ("⟨s⟩(t) has not saturated, so the early frames it is "
                                        "fitted over (up to half of s_L) are not known")
        elif len(ts["t"]):
            half = np.nonzero(ts["mean_cluster_size"] - 1 >= 0.5 * saturated.s_L)[0]
            t_max = ts["t"][half[0]] if len(half) else ts["t"][-1]
            counts = np.column_stack([ts[f"n_s{n}"] for n in range(1, 5)])
            kernel = fit_smoluchowski(ts["t"], counts, t_max_s=t_max)
            if kernel is not None:
                smol = {"n_tot": kernel.n_tot, "tau_s": kernel.tau_s,
                        "tau_err_s": kernel.tau_err_s, "t0_s": kernel.t0_s, "k_per_s": kernel.k,
                        "t_max_s": kernel.t_max_s}
            else:
                left_out["Smoluchowski"] = "the fit to s_1…s_4 did not converge"
        if self.lp_withheld:
            left_out["ℓ_p"] = self.lp_withheld
        if self._sweep.withheld:
            left_out["W"] = self._sweep.withheld
        forecast = self._forecast(growth, ts)
        summary = {
            **self._record(growth, ts, forecast).to_dict(),
            "link_factor": self.link_factor,
            "W_window": self.W_window,
            "forecast": forecast.to_dict(),
            "growth": growth_record(growth, has_tracers=bool(arena.n_tracers)),
            "passage_times_s": [float(v) for v in self._transits()],
            "com_speed_m_s": self._speed.speed_m_s,
            "com_path_speed_m_s": self._speed.path_speed_m_s,
            "t_star_resolved": self._speed.resolved,
            "lp_kappa_m": self._tangents.lp_kappa_m,
            "bond_length_m": _none_if_nan(self._tangents.bond_length_m),
            "n_W_windows": len(self._sweep.widths_m),
            "W_distribution_m": list(self._sweep.widths_m),
            "W_window_end_s": list(self._W_end_s),
            "r_uniform_m": uniform_radius_m(arena.arena_radius_m),
            "r_centralised_m": centralised_radius_m(arena.tracer_diameter_m, arena.n_tracers),
            "psd": psd,
            "smoluchowski": smol,
            "left_out": left_out,
            "dropped_nonfinite_positions": self.dropped_nonfinite,
        }
        return _json_ready(summary)

    def record(self, *, growth: GrowthFit | None | bool = True,
               forecast: SizeForecast | None = None) -> RunSummary:
        """The run's scalars so far as the typed record every output shares.

        Args:
            growth: The ⟨s⟩(t) fit when the caller has it already (None: nothing fits); by
                default it is fitted here.
            forecast: The forecast of s_L when the caller has it; by default computed here.
        """
        fit = self.growth() if growth is True else growth
        fit = fit if isinstance(fit, GrowthFit) else None
        ts = self.timeseries()
        return self._record(fit, ts, forecast or self._forecast(fit, ts))

    def _record(self, growth: GrowthFit | None, ts: dict[str, np.ndarray],
                forecast: SizeForecast) -> RunSummary:
        arena = self.arena
        t_star = self.t_star_s
        lp, w = self.lp_m, self.W_m
        scaled = dimensionless(arena, lp_m=lp, W_m=w, growth=growth, t_star_s=t_star)
        saturated = plateau(growth)
        radius = ts["mean_radius_m"]
        readings = self.t_star_readings()

        interval = forecast.interval
        return RunSummary(**_json_ready({
            "system": arena.system,
            "n_frames": self.n_frames,
            "duration_s": float(ts["t"][-1]) if self.n_frames else 0.0,
            "n_tracers": arena.n_tracers,
            "n_beads": arena.n_beads,
            "arena_diameter_m": arena.arena_diameter_m,
            "lc_m": arena.contour_length_m,
            "s_L": saturated.s_L if saturated else None,
            "s_L_err": saturated.s_L_err if saturated else None,
            "s_norm_L": scaled["s_norm_L"],
            "k_eff": saturated.k_eff if saturated else None,
            "k_eff_err": saturated.k_eff_err if saturated else None,
            "tau_s": saturated.tau_s if saturated else None,
            "saturated": saturated is not None,
            "t_star": t_star,
            "t_star_reading": self.t_star_reading,
            "t_star_passage": readings["passage"],
            "n_passages": len(self._transits()),
            "t_star_ballistic": readings["ballistic"],
            "t_star_contour": readings["contour"],
            "tau_over_t_star": scaled["tau_over_t_star"],
            **(tau_readings(ts) if arena.n_tracers and len(ts["t"]) else {}),
            "lp_m": lp,
            "lp_over_lc": scaled["lp_over_lc"],
            "W_m": w,
            "W_over_D": scaled["W_over_D"],
            "mean_radius_start_m": _none_if_nan(float(radius[0])) if len(radius) else None,
            "mean_radius_end_m": _none_if_nan(float(radius[-1])) if len(radius) else None,
            "s_L_forecast": forecast.s_L,
            "s_L_forecast_low": interval[0] if interval else None,
            "s_L_forecast_high": interval[1] if interval else None,
        }))

    def details(self) -> dict[str, Any]:
        """Curves behind the summary, for the report: P(s) windows, C(s), W distribution."""
        return {
            "psd_windows": self.psd_windows(self.t_star_s),
            "tangent_s_m": self._tangents.s_m,
            "tangent_correlation": self._tangents.correlation,
            "W_distribution_m": np.array(self._sweep.widths_m),
        }


def dimensionless(arena: Arena, *, lp_m: float | None, W_m: float | None,
                  growth: GrowthFit | None, t_star_s: float | None) -> dict[str, float | None]:
    """The paper's scaled quantities, the same offline (summary.json) and live
    (/analysis/summary): ``s_norm_L`` = s_L / N_t, ``tau_over_t_star`` = τ/t*,
    ``lp_over_lc`` = ℓ_p/ℓ_c and ``W_over_D`` = W/D; None where an input is None or the growth
    fit has not saturated."""
    lc = arena.contour_length_m
    growth = plateau(growth)
    return {
        "s_norm_L": growth.s_L / arena.n_tracers if growth and arena.n_tracers else None,
        "tau_over_t_star": growth.tau_s / t_star_s if growth and t_star_s else None,
        "lp_over_lc": lp_m / lc if lp_m is not None and lc > 0 else None,
        "W_over_D": W_m / arena.arena_diameter_m if W_m is not None else None,
    }


def tau_readings(ts: dict[str, np.ndarray]) -> dict[str, float | None]:
    """τ (s) under each reading of the growth (docs/analysis.md), saturated or not, and the
    level reached: Eq. 1 with its start fitted and forced through ⟨s(0)⟩ = 1, the relaxation of
    the number of clusters, Eq. 1 on the weight-average size. Columns of :data:`TIMESERIES_COLUMNS`
    (``weight_mean_size`` may be missing from older files)."""
    t, size = ts["t"], ts["mean_cluster_size"]
    free, forced = fit_growth(t, size), fit_growth(t, size, start=1.0)
    decay = fit_cluster_decay(t, ts["n_clusters"])
    weight = fit_growth(t, ts["weight_mean_size"]) if "weight_mean_size" in ts else None
    return {"tau_free_s": free.tau_s if free else None,
            "tau_forced_s": forced.tau_s if forced else None,
            "tau_n_clusters_s": decay.tau_s if decay else None,
            "tau_weight_s": weight.tau_s if weight else None,
            "s_L_observed": observed_level(t, size)}


def growth_record(fit: GrowthFit | None, *, has_tracers: bool = True) -> dict[str, Any]:
    """The ⟨s⟩(t) fit as summary.json's and /analysis/summary's ``growth``: the verdict, the
    reason when it is not saturated, and the fitted values with their errors either way (an
    unsaturated s_L is a lower bound of the plateau, not the plateau)."""
    if fit is None:
        return {"saturated": False, "reason": "no tracers" if not has_tracers else
                "no saturating exponential fits ⟨s⟩(t): too short, flat or still accelerating"}
    return fit.to_dict()


def _add_counts(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    size = max(len(a), len(b))
    out = np.pad(a, (0, size - len(a))) + np.pad(b, (0, size - len(b)))
    last = np.nonzero(out)[0]
    return out[: last[-1] + 1 if len(last) else 1]


def _none_if_nan(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else value


def _json_ready(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return _none_if_nan(float(value))
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value
