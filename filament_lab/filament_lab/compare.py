"""``filament-lab compare``: a recording against the simulator at matched dimensionless numbers.

The bag is reprocessed first. The simulator then takes σ as the bag's filament width, so D/σ,
ℓ_c/σ, the tracer size and N_t carry over directly. κ is what gives the bag's ℓ_p/ℓ_c: it is
read off the calibration table (κ → ℓ_p/ℓ_c per N, from a committed sweep of the paper's
system; :mod:`filament_lab.calibration`). When the bag's system is the table's (D, tracer size
and N_t within 5 %, 5 % and 20 %), that κ is used as it is. Otherwise it is the start of a few
calibration runs of the matched system, with the tracers, each corrected along the table's own
slope. ℓ_p/ℓ_c is what is matched: κ itself is poorly determined, since activity and
confinement set most of ℓ_p. The matched run lasts as many crossing times T/t* as the
recording, unless ``--max-duration`` cuts it short (then a warning says how short). Both are
overlaid in dimensionless form in ``compare.png``: ⟨s⟩ against t/t*, ⟨r⟩/R against t/t*, the
tangent correlation against s/ℓ_c, and P(s) over the last fifth of each run (late times).
"""

from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from filament_lab_analysis.summary import RunSummary
from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.writer import BagWriter, prepare_output, refuse_existing
from filament_lab_sim.model import SimParams
from filament_lab_sim.run import Simulation, record

from .calibration import Calibration

CALIBRATION_TAU = 200.0
CALIBRATION_ROUNDS = 3


def matched_params(summary: dict[str, Any], *, seed: int = 0) -> SimParams:
    """Simulator parameters with the bag's geometry in units of its filament width."""
    arena = summary["arena"]
    sigma = arena["bead_diameter_m"]
    n_beads = max(int(round(arena["contour_length_m"] / sigma)) + 1, 2)
    return SimParams(
        n_beads=n_beads, n_tracers=arena["n_tracers"], kappa=1.0,
        arena_diameter=arena["arena_diameter_m"] / sigma,
        tracer_diameter=arena["tracer_diameter_m"] / sigma,
        n_reinjectors=int(arena.get("n_reinjectors", 12 if arena["system"] == "sim" else 9)),
        length_unit_m=sigma, seed=seed, preset="compare",
    ).validate()


def _measure(params: SimParams, duration: float, work: Path) -> dict[str, Any]:
    from filament_lab_analysis.reprocess import reprocess

    sim = Simulation(params)
    with BagWriter(work / "bag", arena=sim.arena(), force=True) as bag:
        record(sim, bag, duration=duration)
    return reprocess(work / "bag", work / "report", force=True, progress=False, report=False)


def is_table_system(params: SimParams, table: Calibration) -> bool:
    """Whether ``params`` is the tabulated system (D and d within 5 %, N_t within 20 %, N
    inside the table's lengths, twelve re-injectors)."""
    system = table.system
    return (abs(params.arena_diameter / system["arena_diameter"] - 1) <= 0.05
            and abs(params.tracer_diameter / system["tracer_diameter"] - 1) <= 0.05
            and abs(params.n_tracers / system["n_tracers"] - 1) <= 0.2
            and min(table.curves) <= params.n_beads <= max(table.curves)
            and params.n_reinjectors == 12)


def calibrate_kappa(params: SimParams, target_lp_over_lc: float | None, work: Path,
                    *, rounds: int = CALIBRATION_ROUNDS,
                    table: Calibration | None = None) -> tuple[SimParams, list[dict]]:
    """The κ that gives ``params``' system the target ℓ_p/ℓ_c.

    The table gives κ; for another system that κ is corrected by up to ``rounds`` runs of
    :data:`CALIBRATION_TAU` τ̃ (the tracers stay in: pushing them bends the filament), each
    step taken along the table's slope d ln(ℓ_p/ℓ_c)/d ln κ, never a secant of two noisy runs.

    Returns:
        The parameters with that κ, and the history: the table's entry, then one entry per
        run (``kappa``, ``lp_over_lc``, ``source``, and ``note`` where the target lay outside
        the table).
    """
    history: list[dict] = []
    if target_lp_over_lc is None:
        return params, history
    table = table or Calibration.load()
    choice = table.kappa_for(n_beads=params.n_beads, lp_over_lc=target_lp_over_lc)
    history.append({"kappa": choice.kappa, "source": "table", "note": choice.note,
                    "lp_over_lc": table.lp_over_lc(n_beads=params.n_beads,
                                                   kappa=choice.kappa)})
    chosen = params.with_updates({"kappa": choice.kappa})
    if is_table_system(params, table):
        return chosen, history
    probe = chosen.with_updates({"record_every": 0.5})
    for _ in range(rounds):
        lp_over_lc = _measure(probe, CALIBRATION_TAU, work)["lp_over_lc"]
        history.append({"kappa": probe.kappa, "lp_over_lc": lp_over_lc, "source": "run"})
        if lp_over_lc is None or abs(np.log(lp_over_lc / target_lp_over_lc)) < 0.05:
            break
        step = 0.1  # the table's local slope, by a difference of ±10 % in κ
        up, down = (table.lp_over_lc(n_beads=params.n_beads, kappa=probe.kappa * f)
                    for f in (1 + step, 1 - step))
        slope = max(float(np.log(up / down) / np.log((1 + step) / (1 - step))), 0.2)
        kappa = probe.kappa * (target_lp_over_lc / lp_over_lc) ** (1 / slope)
        probe = probe.with_updates({"kappa": float(np.clip(kappa, 0.01, 1e3))})
    runs = [h for h in history if h["source"] == "run" and h["lp_over_lc"]]
    best = min(runs, default=None,
               key=lambda h: abs(np.log(h["lp_over_lc"] / target_lp_over_lc)))
    return (params.with_updates({"kappa": best["kappa"]}) if best else chosen), history


#: The matched run's ℓ_p/ℓ_c within this factor of the bag's is a match: one seed of 40 τ̃
#: scatters by about a third (tests/filament_lab/test_compare.py).
MATCH_TOLERANCE = 1.5


def compare(bag: Path, out: Path, *, force: bool = False, max_duration: float = 500.0,
            seed: int = 0) -> dict[str, Any]:
    """Reprocess ``bag``, simulate the matched system and write the overlay into ``out``."""
    from filament_lab_analysis.reprocess import reprocess

    keep = (Path(bag),)  # --force never eats the bag
    refuse_existing(out, force=force, keep=keep, kind="folder", marker="compare.json")
    work = Path(tempfile.mkdtemp(prefix="compare-"))
    try:
        measured = reprocess(bag, work / "measured", progress=False, warn=False)
        params = matched_params(measured, seed=seed)
        if measured["lp_over_lc"] is None:
            raise FilamentLabError(
                f"{Path(bag).name}: ℓ_p/ℓ_c cannot be measured from the bag (a filament of "
                f"{measured['n_beads']} bead(s) over {measured['n_frames']} frame(s) gives no "
                "decaying tangent correlation): compare has no stiffness to match, and would "
                "otherwise run at an arbitrary κ")
        params, history = calibrate_kappa(params, measured["lp_over_lc"], work / "calibration")
        t_star_bag = measured["t_star"]
        crossings = measured["duration_s"] / t_star_bag if t_star_bag else None
        duration = max_duration
        warnings = [f"the bag: {text}" for text in measured["warnings"]]
        if crossings:
            probe = _measure(params.with_updates({"n_tracers": 0}), CALIBRATION_TAU,
                             work / "speed")
            if probe["t_star"]:
                wanted = crossings * probe["t_star"]
                duration = float(np.clip(wanted, 10.0, max_duration))
                if wanted > max_duration:
                    warnings.append(
                        f"--max-duration {max_duration:g} τ̃ covers "
                        f"{max_duration / probe['t_star']:.2g} t* of the recording's "
                        f"{crossings:.2g} t*; --max-duration {np.ceil(wanted):.0f} matches all")
        notes = [h["note"] for h in history if h.get("note")]
        warnings += [f"κ calibration: {note}" for note in notes]
        every = max(round(duration / 300 / params.dt), 100)  # a whole number of steps
        params = params.with_updates({"record_every": every * params.dt})
        simulated_summary = _measure(params, duration, work / "simulated")
        bag_lp, sim_lp = measured["lp_over_lc"], simulated_summary["lp_over_lc"]
        if bag_lp and sim_lp and not 1 / MATCH_TOLERANCE <= sim_lp / bag_lp <= MATCH_TOLERANCE:
            warnings.append(f"the matched run's ℓ_p/ℓ_c {sim_lp:.3g} is {sim_lp / bag_lp:.2g}× "
                            f"the bag's {bag_lp:.3g}: no match (a bag of {measured['n_frames']} "
                            "frame(s) may be too short to measure ℓ_p/ℓ_c)")
        result = {
            "bag": str(bag), "matched": params.to_dict(), "kappa_calibration": history,
            "duration_tau": duration, "warnings": warnings,
            "measured": RunSummary.from_dict(measured).to_dict(),
            "simulated": RunSummary.from_dict(simulated_summary).to_dict(),
        }
        # Everything is put together beside the work and copied last, so a crash leaves no
        # half-made out (one without compare.json, which --force would refuse to replace).
        staging = work / "out"
        staging.mkdir()
        shutil.copytree(work / "measured", staging / "measured")
        shutil.copytree(work / "simulated" / "report", staging / "simulated")
        shutil.copytree(work / "simulated" / "bag", staging / "simulated_bag")
        (staging / "compare.json").write_text(json.dumps(result, indent=2) + "\n")
        _overlay(staging)
        prepare_output(out, force=force, keep=keep, kind="folder", marker="compare.json")
        shutil.copytree(staging, out)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return result


def _series(folder: Path) -> dict[str, np.ndarray]:
    import csv

    rows = list(csv.DictReader((folder / "timeseries.csv").open()))
    return {k: np.array([float(r[k]) if r[k] else np.nan for r in rows]) for k in rows[0]}


def _overlay(out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(17, 3.8), layout="constrained")
    for name, colour in (("measured", "C0"), ("simulated", "C3")):
        summary = json.loads((out / name / "summary.json").read_text())
        ts = _series(out / name)
        t_star = summary["t_star"] or 1.0
        radius = summary["arena"]["arena_diameter_m"] / 2
        axes[0].plot(ts["t"] / t_star, ts["mean_cluster_size"], color=colour, lw=0.8, label=name)
        axes[1].plot(ts["t"] / t_star, ts["mean_radius_m"] / radius, color=colour, lw=0.8)
        lp, lc = summary["lp_m"], summary["lc_m"]
        if lp:
            s = np.linspace(0, 1, 50)
            axes[2].plot(s, np.exp(-s * lc / lp), color=colour, label=f"ℓ_p/ℓ_c = {lp / lc:.2f}")
        late = (summary.get("psd") or {}).get("late")
        if late and late.get("counts"):
            counts = np.asarray(late["counts"], dtype=float)
            size = np.nonzero(counts)[0]
            size = size[size > 0]
            if len(size):
                window = f"{late['t_from_s'] / t_star:.3g}–{late['t_to_s'] / t_star:.3g} t*"
                axes[3].loglog(size, counts[size] / counts[1:].sum(), "o", ms=3, color=colour,
                               label=f"{name}, {window}")
    axes[0].set(xlabel="t / t*", ylabel="⟨s⟩")
    axes[1].set(xlabel="t / t*", ylabel="⟨r⟩ / R")
    axes[1].axhline(2 / 3, color="0.6", lw=0.8)
    axes[2].set(xlabel="s / ℓ_c", ylabel="tangent correlation (fit)")
    axes[3].set(xlabel="cluster size s", ylabel="P(s), last fifth of the run")
    for ax in (axes[0], axes[2], axes[3]):
        if ax.get_legend_handles_labels()[0]:  # a bag without tracers or ℓ_p has none
            ax.legend(fontsize=8)
    fig.savefig(out / "compare.png", dpi=110)
    plt.close(fig)
