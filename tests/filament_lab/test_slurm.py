"""docs/slurm_sweep.py against a real single-node SLURM (tests/slurm_cluster.py): what an
outside read found broken (every worker job died at start on a walltime Dask could not read,
and the sweep sat at 0 runs without a word) and what a cluster does to a sweep (a preemption,
a walltime) each run for real. Skipped, with how to install SLURM, where it is not there.
"""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from filament_lab_bags.reader import BagFrames
from slurm_cluster import start
from support import ROOT

pytest.importorskip("dask_jobqueue")
EXAMPLE = ROOT / "docs" / "slurm_sweep.py"
#: A run of the paper's simulation small enough for a test: about 20 s of one core.
RUN = {"preset": "paper", "checkpoint_every": 40,
       "set": {"n_beads": 9, "n_tracers": 60, "record_every": 4}}


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    cluster = start(tmp_path_factory.mktemp("slurm"))
    yield cluster
    cluster.stop()


def _sweep(slurm, tmp_path, *, duration, walltime="00:20:00", python=sys.executable,
           grid=None, checkpoint_every=40):
    config = {**RUN, "duration": duration, "out": str(tmp_path / "sweep"),
              "grid": grid or {"seed": [0]}, "checkpoint_every": checkpoint_every}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(config))
    return subprocess.Popen(
        [sys.executable, EXAMPLE, tmp_path / "s.yaml", "--partition", "debug", "--jobs", "2",
         "--walltime", walltime, "--python", python, "--log-directory", tmp_path / "logs"],
        cwd=tmp_path, env=slurm.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _frames_are_whole(run_dir, duration, record_every):
    """Every frame of the run's bag once, on its grid of record_every τ̃ (nothing lost in a
    killed job, nothing written twice by its redo)."""
    frames = list(BagFrames(run_dir / "bag"))
    stamps = np.array([f.stamp_ns for f in frames], dtype=np.int64)
    steps = np.diff(stamps)
    assert len(frames) == round(duration / record_every) + 1
    assert (steps > 0).all() and len(set(steps.tolist())) == 1


def test_a_small_sweep_runs_on_slurm(slurm, tmp_path):
    proc = _sweep(slurm, tmp_path, duration=40, grid={"seed": [0, 1]})
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "2 runs finished, 0 failed" in out
    for seed in (0, 1):
        _frames_are_whole(tmp_path / "sweep" / f"seed={seed}", 40, 4)


def test_a_cancelled_job_costs_one_redo_from_its_checkpoint(slurm, tmp_path):
    """scancel of the job running the run, after its first checkpoint, as a preemption: the
    run moves to a new job and goes on from that checkpoint; its bag holds every frame once."""
    proc = _sweep(slurm, tmp_path, duration=200)
    run = tmp_path / "sweep" / "seed=0"
    deadline = time.monotonic() + 240
    while not list(run.glob("checkpoint-*.npz")) and time.monotonic() < deadline:
        time.sleep(0.5)
    running = [job for job, state in slurm.jobs() if state == "RUNNING"]
    assert running, (proc.poll(), slurm.jobs())
    assert slurm.run("scancel", running[0]).returncode == 0
    out, err = proc.communicate(timeout=400)
    assert proc.returncode == 0, err
    assert "1 runs finished, 0 failed" in out
    record = yaml.safe_load((run / "run.json").read_text())
    result = yaml.safe_load((run / "result.json").read_text())["row"]
    assert record["starts"] == 2  # one redo …
    assert result["resumed_from_tau"] >= 40 and result["resumed_from_tau"] % 40 == 0  # … from
    _frames_are_whole(run, 200, 4)  # a checkpoint, not from zero


def test_a_job_whose_walltime_ends_mid_run(slurm, tmp_path):
    """--walltime 00:01:00 and a run of some two minutes of one core: SLURM ends the job at its
    time limit (slurmctld says so), a new job takes the run from its last checkpoint."""
    proc = _sweep(slurm, tmp_path, duration=8000, walltime="00:01:00", checkpoint_every=400)
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    assert "Time limit exhausted for JobId=" in slurm.log("slurmctld")
    run = tmp_path / "sweep" / "seed=0"
    assert yaml.safe_load((run / "run.json").read_text())["starts"] >= 2
    assert yaml.safe_load((run / "result.json").read_text())["row"]["resumed_from_tau"] >= 400
    _frames_are_whole(run, 8000, 4)


def test_a_worker_that_cannot_start_is_one_line(slurm, tmp_path):
    proc = _sweep(slurm, tmp_path, duration=40, python="/nonexistent/python3")
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 2, (out, err)
    said = [line for line in err.splitlines() if line.startswith("slurm_sweep:")]
    assert len(said) == 1 and said[0] == err.strip().splitlines()[-1], err
    assert said[0].startswith("slurm_sweep: worker job ") and "Traceback" not in err
    assert "ended before its worker connected: " in said[0]
    assert said[0].endswith("/nonexistent/python3: No such file or directory")


def test_a_walltime_dask_reads():
    """Dask's own parser, not this file's strings, reads the worker lifetime (it was 3h50m,
    which parse_timedelta refuses, and every job died at start)."""
    import importlib.util

    from dask.utils import parse_timedelta

    spec = importlib.util.spec_from_file_location("slurm_sweep", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    for walltime, minutes in (("04:00:00", 230), ("0:20:00", 10), ("00:10:00", 5),
                              ("30:00", 20), ("1:00:30", 50)):
        assert parse_timedelta(example._lifetime(walltime)) == minutes * 60, walltime
    with pytest.raises(SystemExit, match="is not H:MM:SS"):
        example._lifetime("0h10")
