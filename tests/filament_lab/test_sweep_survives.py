"""A sweep survives what a long campaign meets: a worker killed with SIGKILL mid-run, Ctrl-C at
the terminal, and a restart. Real processes throughout (``dask scheduler`` and ``dask worker``
started separately, the CLI in its own process group), and the truth for "nothing lost, nothing
duplicated" is the same run done once, uninterrupted, in another folder."""

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from filament_lab.sweep import expand, load_config
from filament_lab.sweep_run import run_point
from filament_lab_bags.reader import BagFrames

CONFIG = """
duration: {duration}
checkpoint_every: {every}
out: {out}
replicas: {replicas}
set:
  n_tracers: 40
  record_every: 0.5
grid:
  kappa: [0.5, 5.0]
"""

DASK = str(Path(sys.executable).with_name("dask"))


def _cli_argv(*args):
    return [sys.executable, "-c", "import sys; from filament_lab.cli import main; "
            "sys.exit(main(sys.argv[1:]))", *map(str, args)]


def _stamps(bag):
    return np.array([frame.stamp_ns for frame in BagFrames(bag)])


def _timeseries(run_dir):
    return (Path(run_dir) / "report" / "timeseries.csv").read_text()


def _wait_for(predicate, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {what}")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_killed_worker_costs_a_redo_from_the_checkpoint_not_the_run(tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs = [subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], **quiet)]
    try:
        workers = [subprocess.Popen([DASK, "worker", address, "--nthreads", "1", "--no-nanny",
                                     "--no-dashboard"], **quiet) for _ in range(2)]
        procs += workers
        out = tmp_path / "out"
        (tmp_path / "s.yaml").write_text(CONFIG.format(duration=40, every=4, out=out,
                                                       replicas=1))
        time.sleep(2.0)
        sweep = subprocess.Popen(_cli_argv("sweep", tmp_path / "s.yaml", "--scheduler",
                                           address, "--quiet"),
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

        def both_mid_run():
            return sum(1 for d in out.glob("kappa=*") if list(d.glob("checkpoint-*.npz"))
                       and not (d / "result.json").exists()) == 2

        _wait_for(both_mid_run, 120, "both runs to pass a checkpoint")
        os.kill(workers[0].pid, signal.SIGKILL)
        _, err = sweep.communicate(timeout=300)
        assert sweep.returncode == 0, err
    finally:
        for p in reversed(procs):
            p.kill()
            p.wait(timeout=30)
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert sorted(r["name"] for r in rows) == ["kappa=0.5_seed=0", "kappa=5.0_seed=0"]
    redone = [r for r in rows if r["starts"] == "2"]
    assert len(redone) == 1, rows  # the killed worker's run, and only it, started twice
    assert float(redone[0]["resumed_from_tau"]) >= 4  # from a checkpoint, not from scratch
    # The killed attempt's time up to its last checkpoint is counted in the run's cost.
    assert float(redone[0]["wall_s_total"]) > float(redone[0]["wall_s"])
    once = next(r for r in rows if r["starts"] == "1")
    assert float(once["wall_s_total"]) == float(once["wall_s"])
    # Nothing lost or duplicated: the same run in one go gives the same frames and series.
    spec = next(s for s in expand(load_config(tmp_path / "s.yaml"))
                if s["name"] == redone[0]["name"])
    again = run_point(spec, str(tmp_path / "once"))
    assert again["starts"] == 1 and again["resumed_from_tau"] == 0
    stamps = _stamps(out / spec["name"] / "bag")
    assert np.array_equal(stamps, _stamps(tmp_path / "once" / "bag"))
    assert len(stamps) == 81 and np.all(np.diff(stamps) > 0)
    assert _timeseries(out / spec["name"]) == _timeseries(tmp_path / "once")


def test_ctrl_c_stops_cleanly_and_the_same_command_finishes(tmp_path):
    out = tmp_path / "out"
    (tmp_path / "s.yaml").write_text(CONFIG.format(duration=40, every=8, out=out, replicas=3))
    argv = _cli_argv("sweep", tmp_path / "s.yaml", "--quiet")
    sweep = subprocess.Popen(argv, start_new_session=True, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    _wait_for(lambda: (out / "sweep.csv").exists() and len(list(out.glob("*/result.json"))) >= 1,
              180, "a first finished run")
    os.killpg(sweep.pid, signal.SIGINT)  # what Ctrl-C at the terminal sends: the whole group
    _, err = sweep.communicate(timeout=120)
    assert sweep.returncode == 130, err
    assert "Traceback" not in err and "CancelledError" not in err, err
    assert len(err.strip().splitlines()) == 1 and "the same command continues" in err
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    finished = {d.parent.name for d in out.glob("*/result.json")}
    assert {r["name"] for r in rows} == finished and 1 <= len(rows) < 6
    again = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert len(rows) == 6 and len({r["name"] for r in rows}) == 6
    table = json.loads((out / "sweep.json").read_text())
    assert [r["name"] for r in table["runs"]] == [r["name"] for r in rows]
    for row in rows:
        assert len(_stamps(out / row["name"] / "bag")) == 81


def test_until_plateau_goes_on_past_duration_until_s_L_is_known(tmp_path, monkeypatch):
    """The run is extended segment by segment and stops at the first check that finds the
    plateau, or at max_duration; the check itself asks for saturation and s_L to rel_err."""
    from filament_lab_analysis.growth import GrowthFit

    from filament_lab import sweep_run

    spec = {"name": "x", "model": "bd", "preset": "paper", "duration": 2.0,
            "overrides": {"n_tracers": 20, "record_every": 0.5, "seed": 0},
            "until_plateau": {"max_duration": 10.0, "s_L_rel_err": 0.1},
            "checkpoint_every": 1.0, "report": False}
    checks = []

    def found_at_t4(pipeline, rel_err):
        checks.append(pipeline.n_frames)
        return pipeline.n_frames >= 9  # t = 4 τ̃ with a frame every 0.5 τ̃

    monkeypatch.setattr(sweep_run, "at_plateau", found_at_t4)
    row = run_point(spec, str(tmp_path / "a"))
    assert row["duration_tau"] == 4.0 and row["n_frames"] == 9
    assert checks == [5, 7, 9]  # first check at duration, then after each segment
    monkeypatch.setattr(sweep_run, "at_plateau", lambda pipeline, rel_err: False)
    row = run_point(spec, str(tmp_path / "b"))
    assert row["duration_tau"] == 10.0 and row["n_frames"] == 21

    class Fitted:
        def __init__(self, fit):
            self.fit = fit

        def growth(self):
            return self.fit

    monkeypatch.undo()
    good = GrowthFit(s_L=10.0, s_L_err=0.9, k_eff=1.0, k_eff_err=0.1)
    assert sweep_run.at_plateau(Fitted(good), 0.1)
    assert not sweep_run.at_plateau(Fitted(good), 0.05)
    assert not sweep_run.at_plateau(Fitted(GrowthFit(s_L=10.0, s_L_err=0.1, k_eff=1.0,
                                                     k_eff_err=0.1, saturated=False)), 0.1)
    assert not sweep_run.at_plateau(Fitted(None), 0.1)


def test_sigterm_stops_as_ctrl_c_does(tmp_path):
    """SLURM's walltime and `kill` send SIGTERM to the driver alone."""
    out = tmp_path / "out"
    (tmp_path / "s.yaml").write_text(CONFIG.format(duration=40, every=8, out=out, replicas=3))
    sweep = subprocess.Popen(_cli_argv("sweep", tmp_path / "s.yaml", "--quiet"),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for(lambda: (out / "sweep.csv").exists(), 180, "the sweep to start")
    sweep.terminate()
    _, err = sweep.communicate(timeout=120)
    assert sweep.returncode == 130, err
    assert "Traceback" not in err and "the same command continues" in err, err
