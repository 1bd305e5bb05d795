"""Parameter sweeps on Dask that survive: one task per run, each recorded and reprocessed.

A sweep is a YAML file::

    preset: paper          # base parameters (Brownian dynamics)
    duration: 500          # τ̃ per run (at least this long with until_plateau)
    until_plateau:         # optional: go on until ⟨s⟩(t) has saturated, s_L to 10 %
      max_duration: 20000  #   τ̃, the longest a run may go
      s_L_rel_err: 0.1     #   relative error of s_L asked for (default 0.1)
    checkpoint_every: 500  # τ̃ between checkpoints (default: duration / 10, at most 1000)
    out: runs/my_sweep     # a folder per run, sweep.csv and sweep.json beside them
    replicas: 3            # seeds 0, 1, 2 (unless the grid names seed)
    report: false          # figures per run (default false: summary.json and timeseries.csv)
    set:                   # fixed overrides, as sim --set
      record_every: 1      #   τ̃ per frame: ≤ 2 τ̃ resolves t* (docs/analysis.md)
    grid:                  # every combination of these runs
      n_beads: [18, 37]
      kappa: [0.1, 1.0, 10.0]

``grid`` may also name ``preset``: each run then starts from its own preset (the robot
design atlas: ``preset: [atlas_linear, atlas_scoop, …]``), and the other keys override it.

The sweeping model sweeps too: ``model: sweeping``, ``duration`` in sweeps, and ``set`` /
``grid`` over ``L`` (cells), ``n_tracers`` (N_t), ``w`` (half-width, W = 2w + 1 cells) and
``seed``.

Running the same command again continues the sweep: finished runs are kept and skipped, a run
cut off midway continues from its last checkpoint, points added to the grid (or replicas) are
run. A changed base (model, preset, duration, until_plateau, set) is refused unless ``--force``,
which starts the sweep over. ``sweep.csv`` and ``sweep.json`` are rewritten after every finished
run. Runs go to a Dask LocalCluster of one single-threaded worker process per core unless a
scheduler address is given.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

from filament_lab_bags.errors import FilamentLabError, OutputExistsError
from filament_lab_bags.values import is_real, is_whole, whole
from filament_lab_bags.yamlfile import load_yaml

from .sweep_run import SUMMARY_KEYS, finished_row, run_point, write_json_atomic

__all__ = ["SUMMARY_KEYS", "SweepConfigError", "base_of", "expand", "load_config", "run_sweep"]

ALLOWED = {"model", "preset", "duration", "until_plateau", "checkpoint_every", "out",
           "replicas", "report", "set", "grid"}
#: The keys that make two sweeps the same sweep (grid and replicas may grow).
BASE_KEYS = ("model", "preset", "duration", "until_plateau", "set")
SWEEPING_KEYS = {"L": 100, "n_tracers": 800, "w": 5, "seed": 0}
#: The most runs one sweep file may ask for (the paper's whole grid is 1 000).
MAX_RUNS = 100_000


class SweepConfigError(FilamentLabError):
    """The sweep file is missing, malformed or names unknown parameters."""


def _positive(value: Any) -> bool:
    return is_real(value) and value > 0


def load_config(path: Path) -> dict[str, Any]:
    """Read and check a sweep file, every run of it included; returns it with defaults."""
    config = load_yaml(path, error=SweepConfigError, what="sweep file") or {}
    if not isinstance(config, dict):
        raise SweepConfigError(f"{path}: a sweep file is a mapping")
    unknown = sorted(str(k) for k in set(config) - ALLOWED)
    if unknown:
        raise SweepConfigError(f"{path}: unknown keys {', '.join(unknown)}; "
                               f"allowed: {', '.join(sorted(ALLOWED))}")
    for key in ("duration", "out"):
        if key not in config:
            raise SweepConfigError(f"{path}: missing key {key!r}")
    if config.get("model") == "sweeping":
        for key in sorted({"preset", "until_plateau", "checkpoint_every"} & set(config)):
            raise SweepConfigError(f"{path}: {key} is for Brownian-dynamics sweeps, not the "
                                   "sweeping model")
    config.setdefault("model", "bd")
    config.setdefault("preset", "paper")
    config.setdefault("replicas", 1)
    config.setdefault("report", False)
    config.setdefault("set", {})
    config.setdefault("grid", {})
    config.setdefault("until_plateau", None)
    if config["model"] not in ("bd", "sweeping"):
        raise SweepConfigError(f"{path}: model must be bd (Brownian dynamics) or sweeping")
    if not isinstance(config["preset"], str):
        raise SweepConfigError(f"{path}: preset must be a preset's name")
    if not isinstance(config["out"], str) or not config["out"] or "\0" in config["out"]:
        raise SweepConfigError(f"{path}: out must be a folder name")
    config["out"] = str(Path(config["out"]).expanduser())  # the shell would have: ~/runs/x
    for section in ("set", "grid"):
        if not isinstance(config[section], dict):
            raise SweepConfigError(f"{path}: {section!r} must be a mapping")
    for key, values in config["grid"].items():
        if not isinstance(values, list) or not values:
            raise SweepConfigError(f"{path}: grid {key!r} must be a non-empty list")
        if key in config["set"]:
            raise SweepConfigError(f"{path}: {key!r} is in both set and grid")
    if not _positive(config["duration"]):
        raise SweepConfigError(f"{path}: duration must be a positive number of "
                               + ("sweeps" if config["model"] == "sweeping" else "τ̃"))
    replicas = config["replicas"]
    if not (is_whole(replicas) and 1 <= replicas <= MAX_RUNS):
        raise SweepConfigError(f"{path}: replicas must be a whole number from 1 to {MAX_RUNS}")
    config["replicas"] = replicas = int(replicas)
    n_runs = replicas * math.prod(len(v) for v in config["grid"].values())
    if n_runs > MAX_RUNS:
        raise SweepConfigError(f"{path}: {n_runs:,} runs (grid × replicas); at most {MAX_RUNS} "
                               "in one sweep")
    if not isinstance(config["report"], bool):
        raise SweepConfigError(f"{path}: report must be true or false")
    if "seed" in config["set"] and "seed" not in config["grid"]:
        raise SweepConfigError(f"{path}: seed goes in grid (or use replicas: seeds 0, 1, …), "
                               "not in set")
    try:
        if config["model"] == "sweeping":
            _check_sweeping(config)
        else:
            _check_bd(config)
    except FilamentLabError as err:
        raise SweepConfigError(f"{path}: {err}") from None
    for key, values in config["grid"].items():
        if len({json.dumps(v, sort_keys=True) for v in values}) < len(values):
            raise SweepConfigError(f"{path}: grid {key!r} names a value twice")
    return config


def _check_bd(config: dict[str, Any]) -> None:
    from filament_lab_sim.model import coerce_updates, steps_in
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import build_topology, check_layout

    presets = config["grid"].get("preset", [config["preset"]])
    for name in presets:  # a grid over presets: each run's base is its own preset
        if not isinstance(name, str):
            raise FilamentLabError(f"grid: preset must be a preset's name, got {name!r}")
        preset(name)
    base = preset(presets[0])
    duration = float(config["duration"])
    if duration < base.dt:
        raise FilamentLabError(f"duration must be at least one time step ({base.dt:g} τ̃)")
    until = config["until_plateau"]
    if until is not None:
        if not isinstance(until, dict) or set(until) - {"max_duration", "s_L_rel_err"} \
                or "max_duration" not in until:
            raise FilamentLabError("until_plateau takes max_duration (τ̃) and s_L_rel_err")
        until.setdefault("s_L_rel_err", 0.1)
        if not (_positive(until["max_duration"]) and until["max_duration"] >= duration):
            raise FilamentLabError("until_plateau: max_duration must be a number of τ̃ at "
                                   "least duration")
        rel = until["s_L_rel_err"]
        if not (_positive(rel) and rel < 1):
            raise FilamentLabError("until_plateau: s_L_rel_err must be between 0 and 1")
        until["max_duration"] = float(until["max_duration"])
        until["s_L_rel_err"] = float(rel)
    config.setdefault("checkpoint_every", min(duration / 10, 1000.0))
    if not _positive(config["checkpoint_every"]):
        raise FilamentLabError("checkpoint_every must be a positive number of τ̃")
    config["set"] = coerce_updates(config["set"], base, where="set: ")
    config["grid"] = {key: values if key == "preset" else
                      [coerce_updates({key: v}, base, where="grid: ")[key] for v in values]
                      for key, values in config["grid"].items()}
    longest = until["max_duration"] if until is not None else duration
    for run in expand(config):  # every run is checked before anything is created or submitted
        try:
            params = preset(run["preset"]).with_updates(run["overrides"]).validate()
            steps_in(longest, params.dt,
                     name="until_plateau: max_duration" if until else "duration")
            check_layout(params, build_topology(params))
        except FilamentLabError as err:
            raise FilamentLabError(f"run {run['name']}: {err}") from None


def _check_sweeping(config: dict[str, Any]) -> None:
    from filament_lab_sim.sweeping import run_sweeping

    if config["until_plateau"] is not None:
        raise FilamentLabError("until_plateau is for Brownian-dynamics sweeps")
    if not float(config["duration"]).is_integer():
        raise FilamentLabError("duration must be a whole number of sweeps")
    config["duration"] = int(config["duration"])
    from filament_lab_sim.sweeping import MAX_SWEEPS

    if config["duration"] > MAX_SWEEPS:
        raise FilamentLabError(f"duration must be at most {MAX_SWEEPS:,} sweeps")
    config.setdefault("checkpoint_every", None)
    def typed(section: str, key: Any, value: Any) -> int:
        if key not in SWEEPING_KEYS:
            raise FilamentLabError(f"{section}: unknown parameter {key!r} of the sweeping "
                                   f"model; known: {', '.join(SWEEPING_KEYS)}")
        number = whole(value)  # 800 or 8e2, as everywhere
        if number is None:
            raise FilamentLabError(f"{section}: {key} must be a whole number, got {value!r}")
        return number

    config["set"] = {k: typed("set", k, v) for k, v in config["set"].items()}
    config["grid"] = {k: [typed("grid", k, v) for v in vs] for k, vs in config["grid"].items()}
    for run in expand(config):
        p = {**SWEEPING_KEYS, **run["overrides"]}
        if not 0 <= p["seed"] < 2**63:
            raise FilamentLabError(f"run {run['name']}: seed must be in 0 … 2^63 − 1")
        try:
            run_sweeping(L=p["L"], n_tracers=p["n_tracers"], w=p["w"], n_sweeps=0,
                         seed=p["seed"])
        except ValueError as err:
            raise FilamentLabError(f"run {run['name']}: {err}") from None


def expand(config: dict[str, Any]) -> list[dict[str, Any]]:
    """Every run of a sweep as its worker's spec (``name``, ``overrides`` and the base)."""
    keys = list(config["grid"])
    runs = []
    for values in itertools.product(*(config["grid"][k] for k in keys)):
        point = dict(zip(keys, values))
        seeds = [point["seed"]] if "seed" in point else range(config["replicas"])
        for seed in seeds:
            overrides = {**config["set"], **point, "seed": seed}
            name = "_".join(f"{k}={v}" for k, v in {**point, "seed": seed}.items())
            # A grid over presets: the preset is the run's base, not an override.
            base_preset = overrides.pop("preset", config["preset"])
            runs.append({"name": name, "model": config["model"], "preset": base_preset,
                         "overrides": overrides, "duration": config["duration"],
                         "until_plateau": config.get("until_plateau"),
                         "checkpoint_every": config.get("checkpoint_every"),
                         "report": config["report"]})
    return runs


def base_of(config: dict[str, Any]) -> dict[str, Any]:
    """The part of a sweep that must not change between its continuations."""
    return {k: config.get(k) for k in BASE_KEYS}


def _changed_base(out: Path, config: dict[str, Any]) -> list[str]:
    """How the base differs from the sweep recorded in ``out`` ("duration 4 → 5", …); raises
    when ``out`` exists but is not a sweep's folder."""
    try:
        old = json.loads((out / "sweep.json").read_text())["base"]
    except FileNotFoundError:
        if out.is_dir() and not any(out.iterdir()):
            return []
        raise OutputExistsError(f"{out} exists and is not a sweep's folder (no sweep.json): "
                                "not replaced even with --force; choose another out") from None
    except (OSError, ValueError, KeyError, TypeError):
        raise OutputExistsError(f"{out}/sweep.json is unreadable; pass --force to start the "
                                "sweep over") from None
    new = json.loads(json.dumps(base_of(config)))
    return [f"{k} {json.dumps(old.get(k))} → {json.dumps(new.get(k))}" for k in BASE_KEYS
            if old.get(k) != new.get(k)]


def plan(config: dict[str, Any]) -> tuple[list[dict[str, Any]], dict[str, dict[str, Any]]]:
    """Every run and the rows of those already finished in ``out`` (by name)."""
    out = Path(config["out"])
    runs = expand(config)
    done = {}
    for run in runs:
        row = finished_row(out / run["name"], run)
        if row is not None:
            done[run["name"]] = row
    return runs, done


def write_tables(config: dict[str, Any], runs: list[dict[str, Any]],
                 done: dict[str, dict[str, Any]]) -> Path:
    """Rewrite ``sweep.csv`` (one row per finished run, grid order) and ``sweep.json``."""
    out = Path(config["out"])
    # A grid over presets: the preset is a column, so that figures keeps the designs apart.
    by_preset = "preset" in config["grid"]
    rows = [{"name": run["name"], **({"preset": run["preset"]} if by_preset else {}),
             **run["overrides"], **done[run["name"]]} for run in runs if run["name"] in done]
    columns = list(dict.fromkeys(["name", *(k for row in rows for k in row)]))
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in columns})
    path = out / "sweep.csv"
    tmp = out / ".sweep.csv.tmp"
    tmp.write_text(text.getvalue())
    os.replace(tmp, path)
    write_json_atomic(out / "sweep.json", {"base": base_of(config), "config": config,
                                           "n_runs": len(runs), "runs": rows})
    return path


def _ignore_sigint() -> None:
    """On the workers: Ctrl-C at the terminal is the driver's to handle, not theirs."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def check_out(config: dict[str, Any], *, force: bool, keep: tuple[Path, ...] = ()) -> None:
    """Refuse, before anything runs, an ``out`` that holds another sweep (unless ``force``),
    or whose deletion by ``force`` would take more than a sweep (the current folder, the
    sweep file in ``keep``, a folder without ``sweep.json``).

    Raises:
        OutputExistsError: As above.
    """
    from filament_lab_bags.writer import refuse_existing

    out = Path(config["out"])
    if not out.exists():
        return
    if not out.is_dir():  # a file of the user's: a sweep is a folder
        raise OutputExistsError(f"out {out} is a file, not a sweep folder: not replaced even "
                                "with --force; choose another out")
    if force:
        refuse_existing(out, force=True, keep=keep, kind="folder", marker="sweep.json")
        return
    changed = _changed_base(out, config)
    if changed:
        raise OutputExistsError(f"{out} holds a sweep with another base "
                                f"({'; '.join(changed)}); pass --force to start it over")


def run_sweep(config: dict[str, Any], *, scheduler: str | None = None, force: bool = False,
              progress: bool = True, report_line: Any = None,
              keep: tuple[Path, ...] = ()) -> tuple[Path, int, int]:
    """Run, or continue, every run of ``config`` on Dask.

    Returns:
        The path of ``sweep.csv``, the number of runs finished and the number that failed
        (each failure is reported through ``report_line`` in one line with its run's name).

    Raises:
        OutputExistsError: ``out`` holds another sweep (a changed base) and ``force`` is false.
        FilamentLabError: The scheduler cannot be reached (nothing is created then).
    """
    import logging
    import warnings

    from distributed import Client, LocalCluster, as_completed
    from filament_lab_bags.writer import prepare_output
    from tqdm import tqdm

    say = report_line or (lambda text: tqdm.write(text))
    out = Path(config["out"])
    check_out(config, force=force, keep=keep)
    runs, done = plan(config) if not force else (expand(config), {})
    todo = [run for run in runs if run["name"] not in done]
    if not todo:
        return write_tables(config, runs, done), len(done), 0
    cluster = None
    logging.getLogger("distributed").setLevel(logging.ERROR)
    # The scheduler's HTTP server moves to a free port when 8787 is taken (another sweep).
    warnings.filterwarnings("ignore", message="Port .* is already in use")
    import signal

    try:  # connected before anything is created: an unreachable scheduler leaves nothing
        if scheduler is None:
            # The worker processes inherit SIGINT ignored: Ctrl-C is the driver's alone, from
            # their first instant (they would print tracebacks while starting otherwise).
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
            # Workers stopped on Ctrl-C leave Dask's semaphores to multiprocessing's resource
            # tracker, which would warn about them on our stderr at exit: benign, silenced.
            quiet = "ignore:resource_tracker:UserWarning"
            if quiet not in os.environ.get("PYTHONWARNINGS", ""):
                os.environ["PYTHONWARNINGS"] = ",".join(
                    w for w in (os.environ.get("PYTHONWARNINGS"), quiet) if w)
            try:
                cluster = LocalCluster(n_workers=min(os.cpu_count() or 1, max(len(todo), 1)),
                                       threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.CRITICAL)
            finally:
                signal.signal(signal.SIGINT, previous)
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout="10s")
    except Exception as err:  # noqa: BLE001 - a bad address, a refusal, a server not Dask's
        text = str(err).strip().splitlines() or [err.__class__.__name__]
        raise FilamentLabError(f"cannot reach the Dask scheduler {scheduler}: "
                               f"{text[0]}") from None
    failed = 0
    try:
        if scheduler is None:
            client.run(_ignore_sigint)
        if force:
            prepare_output(out, force=True, keep=keep, kind="folder",  # as check_out did
                           marker="sweep.json")
        out.mkdir(parents=True, exist_ok=True)
        path = write_tables(config, runs, done)
        futures = {client.submit(run_point, run, str(out / run["name"]), pure=False,
                                 key=f"run-{run['name']}-{os.urandom(4).hex()}"): run
                   for run in todo}
        bar = tqdm(total=len(runs), initial=len(done), disable=not progress, desc="sweep",
                   unit="run", smoothing=0)
        try:
            for future in as_completed(futures):
                run = futures.pop(future)
                try:
                    done[run["name"]] = future.result()
                except Exception as err:  # noqa: BLE001 - any run's failure is one line
                    failed += 1
                    text = str(err).strip().splitlines()
                    say(f"run {run['name']} failed: "
                        f"{text[0] if text else err.__class__.__name__}")
                else:
                    path = write_tables(config, runs, done)
                bar.update()
        finally:
            bar.close()
            for future in futures:
                future.cancel()
    finally:
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
        client.close()
        if cluster is not None:
            cluster.close()
    return path, len(done), failed
