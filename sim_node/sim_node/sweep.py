"""Parameter sweeps of the simulator on Dask: one task per run, each recorded and reprocessed.

A sweep is a YAML file::

    preset: paper          # base parameters
    duration: 500          # τ̃ per run
    out: runs/my_sweep     # a directory per run, sweep.csv and sweep.json beside them
    replicas: 3            # seeds 0, 1, 2 (unless the grid names seed)
    report: false          # figures per run (default false: summary.json and timeseries.csv)
    set:                   # fixed overrides, as sim --set
      record_every: 5
    grid:                  # every combination of these runs
      n_beads: [18, 37]
      kappa: [0.1, 1.0, 10.0]

Runs go to a Dask LocalCluster of one single-threaded worker process per core unless a
scheduler address is given.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

from bags.errors import FilamentLabError
from bags.yamlfile import load_yaml

SUMMARY_KEYS = ("s_L", "s_L_err", "s_norm_L", "k_eff", "t_star", "tau_over_t_star", "lp_m",
                "lp_over_lc", "W_m", "W_over_D", "n_frames")
ALLOWED = {"preset", "duration", "out", "replicas", "report", "set", "grid"}


class SweepConfigError(FilamentLabError):
    """The sweep file is missing, malformed or names unknown parameters."""


def load_config(path: Path) -> dict[str, Any]:
    """Read and check a sweep file; returns it with defaults filled in."""
    from .model import coerce_updates
    from .presets import preset
    from .run import build_topology

    config = load_yaml(path, error=SweepConfigError, what="sweep file") or {}
    if not isinstance(config, dict):
        raise SweepConfigError(f"{path}: a sweep file is a mapping")
    unknown = sorted(set(config) - ALLOWED)
    if unknown:
        raise SweepConfigError(f"{path}: unknown keys {', '.join(unknown)}; "
                               f"allowed: {', '.join(sorted(ALLOWED))}")
    for key in ("duration", "out"):
        if key not in config:
            raise SweepConfigError(f"{path}: missing key {key!r}")
    config.setdefault("preset", "paper")
    config.setdefault("replicas", 1)
    config.setdefault("report", False)
    config.setdefault("set", {})
    config.setdefault("grid", {})
    if not isinstance(config["preset"], str):
        raise SweepConfigError(f"{path}: preset must be a preset's name")
    if not isinstance(config["out"], str) or not config["out"]:
        raise SweepConfigError(f"{path}: out must be a folder name")
    try:
        base = preset(config["preset"])
    except FilamentLabError as err:
        raise SweepConfigError(f"{path}: {err}") from None
    for section in ("set", "grid"):
        if not isinstance(config[section], dict):
            raise SweepConfigError(f"{path}: {section!r} must be a mapping")
    for key, values in config["grid"].items():
        if not isinstance(values, list) or not values:
            raise SweepConfigError(f"{path}: grid {key!r} must be a non-empty list")
    duration = config["duration"]
    if not (isinstance(duration, (int, float)) and not isinstance(duration, bool)
            and math.isfinite(duration) and duration > 0):
        raise SweepConfigError(f"{path}: duration must be a positive number of τ̃")
    replicas = config["replicas"]
    if not (isinstance(replicas, int) and not isinstance(replicas, bool) and replicas >= 1):
        raise SweepConfigError(f"{path}: replicas must be a positive integer")
    if not isinstance(config["report"], bool):
        raise SweepConfigError(f"{path}: report must be true or false")
    try:
        config["set"] = coerce_updates(config["set"], base, where="set: ")
        config["grid"] = {key: [coerce_updates({key: v}, base, where="grid: ")[key]
                                for v in values] for key, values in config["grid"].items()}
        # Every run is checked here, before anything is created or submitted.
        for run in expand(config):
            params = base.with_updates(run["overrides"]).validate()
            build_topology(params)
    except FilamentLabError as err:
        raise SweepConfigError(f"{path}: {err}") from None
    return config


def expand(config: dict[str, Any]) -> list[dict[str, Any]]:
    """Every run of a sweep as a dictionary of parameter overrides (with its name)."""
    keys = list(config["grid"])
    runs = []
    for values in itertools.product(*(config["grid"][k] for k in keys)):
        point = dict(zip(keys, values))
        seeds = [point["seed"]] if "seed" in point else range(config["replicas"])
        for seed in seeds:
            overrides = {**config["set"], **point, "seed": seed}
            name = "_".join(f"{k}={v}" for k, v in {**point, "seed": seed}.items())
            runs.append({"name": name, "overrides": overrides})
    return runs


def run_one(preset_name: str, overrides: dict[str, Any], duration: float, run_dir: str,
            report: bool) -> dict[str, Any]:
    """One run on a worker: simulate into ``run_dir/bag``, reprocess into ``run_dir/report``."""
    from analysis.reprocess import reprocess
    from bags.writer import BagWriter

    from .presets import preset
    from .run import Simulation, record

    base = preset(preset_name)
    sim = Simulation(base.with_updates(overrides))
    directory = Path(run_dir)
    with BagWriter(directory / "bag", arena=sim.arena()) as bag:
        timing = record(sim, bag, duration=duration)
    summary = reprocess(directory / "bag", directory / "report", progress=False, report=report)
    return {**{k: summary.get(k) for k in SUMMARY_KEYS}, "steps_per_s": timing["steps_per_s"]}


def run_sweep(config: dict[str, Any], *, scheduler: str | None = None, force: bool = False,
              progress: bool = True) -> Path:
    """Run every point of ``config`` on Dask; returns the path of ``sweep.csv``."""
    from bags.writer import prepare_output, refuse_existing
    from distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    out = Path(config["out"])
    runs = expand(config)
    cluster = None
    refuse_existing(out, force=force)  # before any worker starts
    try:  # connected before anything is created: an unreachable scheduler leaves nothing
        if scheduler is None:
            cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout="10s")
    except OSError as err:
        raise FilamentLabError(f"cannot reach the Dask scheduler {scheduler}: "
                               f"{str(err).splitlines()[0]}") from None
    try:
        prepare_output(out, force=force)
        out.mkdir(parents=True)
    except BaseException:
        client.close()
        if cluster is not None:
            cluster.close()
        raise
    rows = []
    try:
        futures = {client.submit(run_one, config["preset"], run["overrides"],
                                 float(config["duration"]), str(out / run["name"]),
                                 bool(config["report"]), pure=False): run for run in runs}
        for future in tqdm(as_completed(futures), total=len(futures), disable=not progress,
                           desc="sweep", unit="run"):
            run = futures[future]
            try:
                result = future.result()
            except FilamentLabError as err:
                result = {"error": str(err)}
            rows.append({"name": run["name"], **run["overrides"], **result})
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: r["name"])
    columns = list(dict.fromkeys(k for row in rows for k in row))
    path = out / "sweep.csv"
    with path.open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in columns})
    (out / "sweep.json").write_text(json.dumps({"config": config, "runs": rows}, indent=2))
    return path
