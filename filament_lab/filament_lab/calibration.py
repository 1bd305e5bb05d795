"""κ → ℓ_p/ℓ_c of the simulated filament, per number of beads, from a committed sweep.

ℓ_p is set mostly by activity and confinement, not by κ alone: at κ → 0 the excluded volume of
beads i and i + 2 keeps ℓ_p near 1.7 σ, and ℓ_p grows roughly as 1.6 κ σ only for stiff
filaments. So the worm-like-chain guess κ = ℓ_p/(2b) is far off. Short runs are too noisy to
invert on their own: 60 τ̃ gave ℓ_p/ℓ_c = 0.17, 0.34 and 0.31 at κ = 1.32, 1.61 and 1.80. The
table (``data/calibration.csv``) holds 1 000 τ̃ runs of the paper's system (D = 50 σ, N_t = 600,
d = 0.5 σ), made from ``sweeps/calibration`` by ``sweeps/make_calibration.py``. Each length's
curve is made monotone (stiffer is never more bent) before it is inverted.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

TABLE = Path(__file__).with_name("data") / "calibration.csv"
COLUMNS = ("n_beads", "kappa", "lp_over_lc", "arena_diameter", "n_tracers", "tracer_diameter",
           "duration_tau")


@dataclass(frozen=True)
class KappaChoice:
    """κ for a target ℓ_p/ℓ_c, and whether the target lay inside the table.

    Attributes:
        kappa: Bending stiffness (kT).
        note: Why the target could not be met (below the most flexible or above the stiffest
            filament tabulated, or a length outside the table), or None.
    """

    kappa: float
    note: str | None = None


@dataclass(frozen=True)
class Calibration:
    """The tabulated curves ℓ_p/ℓ_c(κ), one per number of beads.

    Attributes:
        curves: For each N, (κ, ℓ_p/ℓ_c) sorted by κ, the second made non-decreasing.
        system: The runs' arena diameter (σ), N_t and tracer diameter (σ).
    """

    curves: dict[int, tuple[np.ndarray, np.ndarray]]
    system: dict[str, float] = field(default_factory=dict)

    @classmethod
    def load(cls, path: Path = TABLE) -> Calibration:
        """Read the table (columns :data:`COLUMNS`)."""
        with path.open() as stream:
            rows = list(csv.DictReader(stream))
        curves = {}
        for n in sorted({int(r["n_beads"]) for r in rows}):
            mine = sorted((float(r["kappa"]), float(r["lp_over_lc"])) for r in rows
                          if int(r["n_beads"]) == n)
            kappa = np.array([k for k, _ in mine])
            lp = np.maximum.accumulate(np.array([v for _, v in mine]))
            curves[n] = (kappa, lp)
        first = rows[0]
        system = {k: float(first[k]) for k in ("arena_diameter", "n_tracers", "tracer_diameter")}
        return cls(curves=curves, system=system)

    def lp_over_lc(self, *, n_beads: int, kappa: float) -> float:
        """ℓ_p/ℓ_c at κ for N beads, interpolated in log κ and log ℓ_p/ℓ_c (and in N)."""
        def at(n: int) -> float:
            k, lp = self.curves[n]
            return float(np.exp(np.interp(np.log(kappa), np.log(k), np.log(lp))))

        low, high, w = self._bracket(n_beads)
        return float(np.exp((1 - w) * np.log(at(low)) + w * np.log(at(high))))

    def kappa_for(self, *, n_beads: int, lp_over_lc: float) -> KappaChoice:
        """The κ whose tabulated ℓ_p/ℓ_c at N beads is ``lp_over_lc``.

        Targets outside the curve give its end κ with a note. For N between two tabulated
        lengths, log κ is interpolated linearly in N; outside them the nearest length is used
        (with a note).
        """
        low, high, w = self._bracket(n_beads)
        notes = []
        if n_beads < min(self.curves) or n_beads > max(self.curves):
            notes.append(f"N = {n_beads} is outside the table's {min(self.curves)}–"
                         f"{max(self.curves)}; the nearest length is used")
        logs = []
        for n in (low, high):
            k, lp = self.curves[n]
            if lp_over_lc < lp[0]:
                notes.append(f"ℓ_p/ℓ_c = {lp_over_lc:.3g} is below the most flexible filament "
                             f"of {n} beads ({lp[0]:.3g} at κ = {k[0]:g})")
            elif lp_over_lc > lp[-1]:
                notes.append(f"ℓ_p/ℓ_c = {lp_over_lc:.3g} is above the stiffest filament of "
                             f"{n} beads ({lp[-1]:.3g} at κ = {k[-1]:g})")
            # Strictly increasing abscissae for the inverse: flat stretches get a tiny slope.
            x = np.log(lp) + 1e-9 * np.arange(len(lp))
            logs.append(float(np.interp(np.log(lp_over_lc), x, np.log(k))))
        kappa = float(np.exp((1 - w) * logs[0] + w * logs[1]))
        return KappaChoice(kappa=kappa, note="; ".join(dict.fromkeys(notes)) or None)

    def _bracket(self, n_beads: int) -> tuple[int, int, float]:
        lengths = sorted(self.curves)
        if n_beads <= lengths[0]:
            return lengths[0], lengths[0], 0.0
        if n_beads >= lengths[-1]:
            return lengths[-1], lengths[-1], 0.0
        high = next(n for n in lengths if n >= n_beads)
        low = max(n for n in lengths if n <= n_beads)
        return low, high, 0.0 if high == low else (n_beads - low) / (high - low)


def table_rows(sweep_csv: Path) -> list[dict[str, float]]:
    """The table's rows from a calibration sweep's ``sweep.csv`` (runs with an ℓ_p only)."""
    from filament_lab_sim.presets import preset

    base = preset("paper")
    with sweep_csv.open() as stream:
        rows = list(csv.DictReader(stream))
    out = []
    for r in rows:
        if not r.get("lp_over_lc"):
            continue
        out.append({"n_beads": int(r.get("n_beads") or base.n_beads),
                    "kappa": float(r["kappa"]), "lp_over_lc": float(r["lp_over_lc"]),
                    "arena_diameter": float(r.get("arena_diameter") or base.arena_diameter),
                    "n_tracers": int(r.get("n_tracers") or base.n_tracers),
                    "tracer_diameter": float(r.get("tracer_diameter") or base.tracer_diameter),
                    "duration_tau": float(r["duration_tau"])})
    return sorted(out, key=lambda r: (r["n_beads"], r["kappa"]))
