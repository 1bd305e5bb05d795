"""``sweep --dry-run``: the runs of a sweep, where each stands, and the core-hours left.

The cost is not guessed from a table: the engine is timed here, now, at each system size of the
sweep (a short run after a warm-up, on this machine's core), and the simulated time each run
still needs is divided by that speed. With ``until_plateau`` a run's length is not known in
advance, so the estimate is a range: every run stopping at ``duration``, or going on to
``max_duration``.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from .sweep import SWEEPING_KEYS, plan
from .sweep_run import checkpoints

#: A long run's mean time per step over a fresh state's: tracers gathered into clusters have
#: fuller neighbour lists (1.14 measured over 25 M steps at N = 37: bench_engine.py
#: --paper-length, bench/results/bench_engine_paper_length.txt).
LONG_RUN_FACTOR = 1.14
#: Speed of each of several runs at once over one run alone: two runs on this machine's two
#: cores gave 1.83× one core (the same benchmark), so workers do not add up to n× one core.
PARALLEL_EFFICIENCY = 1.83 / 2
#: Keys that do not change the engine's cost per step (a size is the rest).
_NO_COST = ("seed", "kappa", "record_every", "preset", "f_p", "length_unit_m", "time_unit_s")


def _size(overrides: dict[str, Any]) -> tuple:
    return tuple(sorted((k, str(v)) for k, v in overrides.items() if k not in _NO_COST))


def bd_steps_per_s(params: Any, *, steps: int = 20_000) -> float:
    """The engine's speed for ``params`` on this core (steps/s), after a warm-up."""
    from filament_lab_sim.run import Simulation

    sim = Simulation(params)
    sim.run(2_000)  # compiles (or loads the cache) and settles the neighbour lists
    t0 = time.perf_counter()
    sim.run(steps)
    return steps / (time.perf_counter() - t0)


def sweeping_sweeps_per_s(p: dict[str, int], *, sweeps: int = 200) -> float:
    """The sweeping model's speed for ``p`` (sweeps/s), after a warm-up."""
    from filament_lab_sim.sweeping import run_sweeping

    run_sweeping(L=p["L"], n_tracers=p["n_tracers"], w=p["w"], n_sweeps=5, seed=p["seed"])
    t0 = time.perf_counter()
    run_sweeping(L=p["L"], n_tracers=p["n_tracers"], w=p["w"], n_sweeps=sweeps, seed=p["seed"])
    return sweeps / (time.perf_counter() - t0)


def _cut_off_at(directory: Path, dt: float) -> float:
    """Simulated time (τ̃) of a cut-off run's newest checkpoint; 0 when there is none."""
    for _, path in checkpoints(directory):
        try:
            with np.load(path, allow_pickle=False) as data:
                return float(data["step"]) * dt
        except (OSError, ValueError, KeyError):
            continue
    return 0.0


def dry_run(config: dict[str, Any], *, workers: int) -> list[str]:
    """The lines ``sweep --dry-run`` prints: one per run, the speeds measured, the total."""
    from filament_lab_sim.presets import preset

    out = Path(config["out"])
    runs, done = plan(config)
    speeds: dict[tuple, float] = {}
    lo = hi = 0.0
    lines = []
    bd = config["model"] == "bd"
    until = config.get("until_plateau")
    width = max(len(run["name"]) for run in runs)
    for run in runs:
        if run["name"] in done:
            lines.append(f"  {run['name']:<{width}}  finished")
            continue
        size = _size(run["overrides"])
        if bd:
            params = preset(config["preset"]).with_updates(run["overrides"]).validate()
            if size not in speeds:
                speeds[size] = bd_steps_per_s(params)
            start = _cut_off_at(out / run["name"], params.dt)
            need_lo = max(float(config["duration"]) - start, 0.0)
            need_hi = max((until["max_duration"] if until else config["duration"]) - start, 0.0)
            lo += need_lo / params.dt / speeds[size] * LONG_RUN_FACTOR
            hi += need_hi / params.dt / speeds[size] * LONG_RUN_FACTOR
            state = f"cut off at {start:g} τ̃" if start else "to run"
            span = f"{need_lo:g} τ̃" + (f" to {need_hi:g} τ̃" if need_hi > need_lo else "")
            if start:
                span += " left" if need_hi else " left (its end is written when it resumes)"
        else:
            p = {**SWEEPING_KEYS, **run["overrides"]}
            if size not in speeds:
                speeds[size] = sweeping_sweeps_per_s(p)
            lo += config["duration"] / speeds[size]
            hi = lo
            state, span = "to run", f"{config['duration']} sweeps"
        lines.append(f"  {run['name']:<{width}}  {state}, {span}")
    unit = "steps/s" if bd else "sweeps/s"
    head = (f"{len(runs)} runs in {out}: {len(done)} finished, {len(runs) - len(done)} to run "
            f"or continue")
    measured = [f"speed measured here, one core: {', '.join(f'{k}={v}' for k, v in size) or 'base'}"
                f": {speed:,.0f} {unit}" for size, speed in speeds.items()]
    ranged = hi > lo * 1.0001
    total = _hours(lo) + (f" to {_hours(hi)}" if ranged else "")
    speedup = workers * PARALLEL_EFFICIENCY if workers > 1 else 1.0
    wall = _hours(lo / speedup) + (f" to {_hours(hi / speedup)}" if ranged else "")
    tail = (f"estimate: {total} core-hours of simulation left"
            + (" (every run stopping at duration, or going on to max_duration)" if ranged else "")
            + f"; {wall} h on {workers} worker{'s' if workers != 1 else ''}"
            + (f" (each at {PARALLEL_EFFICIENCY:.3g} of a lone run's speed, as two runs on two "
               "cores measured)" if workers > 1 else "")
            + (f" (a long run is {LONG_RUN_FACTOR:g}× slower per step than a fresh one; "
               "recording and reprocessing add a few per cent)" if bd else ""))
    return [head, *lines, *measured, tail]


def _hours(seconds: float) -> str:
    """Hours with sensible digits: 0.0012, 0.54, 2.7, 41."""
    hours = seconds / 3600
    return f"{hours:.2g}" if hours < 10 else f"{hours:.0f}"
