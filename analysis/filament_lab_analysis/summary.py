"""One run's results as one typed record, with one set of names wherever they appear.

``summary.json`` (reprocess), ``/analysis/summary`` (analysis_node, live), each row of a
sweep's ``sweep.csv``, ``compare.json`` and ``filament-lab figures`` all carry a
:class:`RunSummary` under the same keys. The topics keep the design's names
(``/analysis/persistence_length_m`` carries ``lp_m``, ``/analysis/sweep_width_m`` ``W_m``,
``/analysis/t_star_s`` ``t_star``, ``/analysis/k_eff_per_s`` ``k_eff``). A quantity that cannot
be computed is None, never a made-up number.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from filament_lab_bags.values import whole


@dataclass(frozen=True)
class RunSummary:
    """The scalars of one run, SI units.

    Attributes:
        system: ``sim``, ``robot``, ``worm``, ``toy`` (the sweeping model), … (from /arena).
        n_frames: Frames analysed.
        duration_s: Time from the first frame to the last (s).
        n_tracers: N_t.
        n_beads: N.
        arena_diameter_m: D (m); for the sweeping model the box side L.
        lc_m: Contour length ℓ_c (m).
        s_L: ⟨s⟩_L − 1, the fitted long-time size minus one; None unless saturated.
        s_L_err: Its standard error.
        s_norm_L: s_L / N_t.
        k_eff: Growth rate k_eff (1/s); for the sweeping model, per sweep.
        k_eff_err: Its standard error (1/s).
        tau_s: τ = 1/k_eff (s).
        saturated: Whether ⟨s⟩(t) reached its plateau (docs/analysis.md); s_L, k_eff and the
            scaled forms are None otherwise.
        t_star: t* (s) under ``t_star_reading``; one sweep for the sweeping model.
        t_star_reading: Which reading ``t_star`` is: ``passage`` (the paper's, .tex lines 71 and
            149: the median wall-to-wall transit of the centre of mass,
            :func:`filament_lab_analysis.spatial.passage_t_star_s`), or ``ballistic`` where the run
            shows
            fewer than two transits (then named so, never silently); ``one sweep`` for the
            sweeping model.
        t_star_passage: t* as the median transit (s); None with fewer than two transits.
        n_passages: Transits behind ``t_star_passage``.
        t_star_ballistic: D over the centre of mass's ballistic MSD speed (s).
        t_star_contour: D over the mean bead speed along the contour (s).
        tau_over_t_star: τ / t*.
        tau_forced_s: τ of Eq. 1 forced through ⟨s(0)⟩ = 1 (s), saturated or not.
        tau_free_s: τ of Eq. 1 with its start fitted (s), saturated or not (``tau_s`` is this
            one when saturated).
        tau_n_clusters_s: τ of the number of clusters' relaxation N_c(t) (s).
        tau_weight_s: τ of Eq. 1 fitted to the weight-average size Σ s² n_s / N_t (s).
        s_L_observed: The level reached: ⟨s⟩ − 1 averaged over the last tenth of the run (an
            observation, where s_L is a fit).
        lp_m: Persistence length ℓ_p (m).
        lp_over_lc: ℓ_p / ℓ_c.
        W_m: Sweep width W (m).
        W_over_D: W / D.
        mean_radius_start_m: ⟨r⟩ at the first frame (m).
        mean_radius_end_m: ⟨r⟩ at the last frame (m).
        s_L_forecast: The forecast of s_L from the master curve at this W and the ⟨s⟩(t)
            series so far (:mod:`filament_lab_analysis.forecast`); None before either is known.
        s_L_forecast_low: The low end of its 95 % interval.
        s_L_forecast_high: The high end; None when the level already reached lies above the
            forecast's whole interval (the curve does not describe the run).
    """

    system: str = "sim"
    n_frames: int = 0
    duration_s: float | None = None
    n_tracers: int = 0
    n_beads: int = 0
    arena_diameter_m: float | None = None
    lc_m: float | None = None
    s_L: float | None = None
    s_L_err: float | None = None
    s_norm_L: float | None = None
    k_eff: float | None = None
    k_eff_err: float | None = None
    tau_s: float | None = None
    saturated: bool = False
    t_star: float | None = None
    t_star_reading: str = "passage"
    t_star_passage: float | None = None
    n_passages: int = 0
    t_star_ballistic: float | None = None
    t_star_contour: float | None = None
    tau_over_t_star: float | None = None
    tau_forced_s: float | None = None
    tau_free_s: float | None = None
    tau_n_clusters_s: float | None = None
    tau_weight_s: float | None = None
    s_L_observed: float | None = None
    lp_m: float | None = None
    lp_over_lc: float | None = None
    W_m: float | None = None
    W_over_D: float | None = None
    mean_radius_start_m: float | None = None
    mean_radius_end_m: float | None = None
    s_L_forecast: float | None = None
    s_L_forecast_low: float | None = None
    s_L_forecast_high: float | None = None

    #: The columns a sweep's table takes, in this order.
    TABLE = ("system", "s_L", "s_L_err", "s_norm_L", "k_eff", "saturated", "t_star",
             "t_star_reading", "tau_over_t_star", "lp_m", "lp_over_lc", "W_m", "W_over_D",
             "lc_over_D", "n_frames")

    @property
    def lc_over_D(self) -> float | None:
        """ℓ_c / D."""
        if self.lc_m is None or not self.arena_diameter_m:
            return None
        return self.lc_m / self.arena_diameter_m

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Every field's name."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> RunSummary:
        """The record in a summary.json, a live summary or a table row (other keys ignored;
        ``saturated`` read from ``growth`` where the dict has only that)."""
        known = {}
        for name in cls.names():
            if name in values and values[name] not in ("", None):
                known[name] = values[name]
        if "t_star" in known and "t_star_reading" not in values and \
                values.get("system") != "toy":
            # Written before t* had readings: its t* is D over the ballistic speed.
            known["t_star_reading"] = "ballistic"
            known.setdefault("t_star_ballistic", known["t_star"])
        if values.get("system") == "toy" and "t_star_reading" not in known:
            known["t_star_reading"] = "one sweep"
        if "saturated" not in known and isinstance(values.get("growth"), dict):
            known["saturated"] = bool(values["growth"].get("saturated"))
        if isinstance(known.get("saturated"), str):
            known["saturated"] = known["saturated"] == "True"
        kinds = {f.name: f.type for f in dataclasses.fields(cls)}
        for name, value in known.items():
            try:
                if kinds[name] in ("int",):
                    number = whole(float(value))
                    if number is None:
                        raise ValueError
                    known[name] = number
                elif kinds[name] in ("float | None",):
                    known[name] = float(value)
                elif (kinds[name] in ("str",) and not isinstance(value, str)) or (
                        kinds[name] in ("bool",) and not isinstance(value, bool)):
                    raise TypeError
            except (TypeError, ValueError, OverflowError):
                what = {"int": "a whole number up to 2^53", "str": "a text",
                        "bool": "true or false"}.get(str(kinds[name]), "a number")
                shown = repr(value) if len(repr(value)) <= 24 else f"{repr(value)[:20]}…"
                raise ValueError(f"{name} is {shown}, not {what}") from None
        return cls(**known)

    def to_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready."""
        return dataclasses.asdict(self)

    def row(self) -> dict[str, Any]:
        """The columns of :attr:`TABLE`."""
        return {name: getattr(self, name) for name in self.TABLE}
