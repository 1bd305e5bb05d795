"""`filament-lab sim`: bags that reprocess unchanged, resume, presets, bad input."""

import json

import numpy as np
import pytest
from filament_lab_bags.reader import BagFrames
from filament_lab_sim.presets import PRESETS, paper_grid, preset
from filament_lab_sim.run import Simulation
from support import assert_one_line_error


def test_sim_bag_is_self_describing_and_reprocesses(cli, tmp_path):
    proc = cli("sim", "--preset", "paper", "--set", "n_tracers=80", "--set", "record_every=0.5",
               "--duration", "5", "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    frames = BagFrames(tmp_path / "bag")
    got = list(frames)
    arena = frames.arena
    assert len(got) == 11 and arena.system == "sim" and arena.n_tracers == 80
    assert arena.n_beads == 37 and arena.contour_length_m == pytest.approx(36e-3)
    assert arena.extra["kappa"] == 1.0 and arena.extra["seed"] == 0
    assert arena.extra["units"] == {"sigma_m": 1e-3, "tau_s": 1.0} and arena.extra["code_version"]
    assert got[1].stamp_ns - got[0].stamp_ns == 500_000_000
    assert got[0].beads.shape == (37, 2) and got[0].tracers.shape == (80, 2)
    # Head first: the active force points from bead i to i+1, so /chain[0] leads.
    heading = got[-1].beads[0] - got[-1].beads[1]
    travel = got[-1].beads.mean(axis=0) - got[-3].beads.mean(axis=0)
    assert np.dot(heading, travel) > 0
    proc = cli("reprocess", tmp_path / "bag", "--out", tmp_path / "rep", "--quiet")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert summary["lc_m"] == pytest.approx(36e-3) and summary["t_star"] > 0


def test_zero_tracers(cli, tmp_path):
    proc = cli("sim", "--set", "n_tracers=0", "--duration", "2", "--out", tmp_path / "bag",
               "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert {f.tracers.shape for f in BagFrames(tmp_path / "bag")} == {(0, 2)}


def test_resume_continues_bit_identically(cli, tmp_path):
    common = ["--set", "n_tracers=60", "--set", "record_every=1"]
    assert cli("sim", *common, "--duration", "4", "--out", tmp_path / "full",
               "--quiet").returncode == 0
    proc = cli("sim", *common, "--duration", "2", "--out", tmp_path / "first", "--checkpoint",
               tmp_path / "ck.npz", "--checkpoint-every", "5000", "--quiet")
    assert proc.returncode == 0, proc.stderr
    proc = cli("sim", "--resume", tmp_path / "ck.npz", "--duration", "2", "--out",
               tmp_path / "second", "--quiet")
    assert proc.returncode == 0, proc.stderr
    full, second = list(BagFrames(tmp_path / "full")), list(BagFrames(tmp_path / "second"))
    assert second[0].stamp_ns == full[2].stamp_ns
    for a, b in zip(full[2:], second):
        assert np.array_equal(a.beads, b.beads) and np.array_equal(a.tracers, b.tracers)


@pytest.mark.parametrize("args, words", [
    (["--preset", "nope"], "unknown preset"),
    (["--set", "colour=3"], "unknown --set key"),
    (["--set", "arena_diameter=-5"], "arena_diameter must be positive"),
    (["--set", "n_beads=0"], "n_beads"),
    (["--set", "n_tracers=2.5"], "--set n_tracers must be a whole number"),
    (["--set", "n_tracers=100000"], "do not fit"),
    (["--set", "n_beads"], "key=value"),
    (["--set", "topology=starfish", "--set", 'topology_args={"arms": 3, "arm_beads": 100000000}'],
     "arm_beads of starfish must be a whole number from 1 to 23"),
    (["--set", "topology=starfish", "--set", 'topology_args={"arms": 7}'],
     "arms of starfish must be a whole number from 1 to 6"),
    (["--set", "topology=starfish", "--set", 'topology_args={"arms": "x"}'], "got 'x'"),
    (["--set", "topology=starfish", "--set", 'topology_args={"arms": 2, "branch": 1}'],
     "starfish takes no argument 'branch' (it takes: arms, arm_beads)"),
    # Each of these ended in a traceback or a NaN warning before the arguments were checked.
    (["--set", "topology=split_tail", "--set", 'topology_args={"branch": -1}'],
     "branch of split_tail must be a whole number from 1 to 10000, got -1"),
    (["--set", "topology=snake", "--set", 'topology_args={"head_f_p": "x"}'],
     "head_f_p of snake must be a number from 0 to 1e+06, got 'x'"),
    (["--set", "topology=snake", "--set", 'topology_args={"head_gamma": 0}'],
     "head_gamma of snake must be a number from 1e-06"),
    (["--set", "topology=scoop", "--set", 'topology_args={"curvature_rad": null}'],
     "curvature_rad of scoop must be a number from -3.14159 to 3.14159, got None"),
    (["--set", "topology_args=[1"], "'[1' is not JSON (Expecting ',' delimiter)"),
    (["--set", "topology_args=[1]"], "takes a JSON object such as"),
    (["--set", "topology=blob"], "topology 'blob' is not one of linear, split_tail"),
    (["--set", "seed=1", "--set", "seed=2"], "--set seed is given twice"),
    (["--set", "seed=\uff11"], "--set seed must be a whole number (such as 600 or 6e2), got"),
    (["--duration", "\uff11"], "argument --duration: must be a finite number"),
    (["--duration", "1e-5"], "--duration 1e-05 τ̃ is less than one time step (dt = 0.0001 τ̃)"),
    (["--duration", "-1"], "--duration must be a positive number of τ̃"),
    (["--checkpoint-every", "2.5"], "argument --checkpoint-every: must be a whole number"),
    (["--set", "arena_diameter=2e5"],
     "arena_diameter must be positive and at most 5000, got 200000.0"),
    (["--set", "time_unit_s=1e300"], "time_unit_s must be from 1e-12 to 1e+06"),
    (["--set", "n_reinjectors=1e9"], "n_reinjectors must be from 0 to 10000"),
    (["--set", "dt=1e-300"], "dt must be from 1e-09 to 1"),
    (["--set", "dt=1e300"], "dt must be from 1e-09 to 1"),
    (["--duration", "1e300"], "at most 1e+11 (about a week of one core)"),
    (["--duration", "1e308"], "--duration 1e+308 τ̃ is over 1e308 steps"),  # an OverflowError
    (["--duration", "inf"], "argument --duration: must be a finite number"),
])
def test_bad_input_is_one_line(cli_here, tmp_path, args, words):
    """(arena_diameter 2e5 once asked for 147 GiB, time_unit_s 1e300 overflowed the stamps,
    n_reinjectors 1e9, dt 1e-300 and a duration of 1e300 τ̃ ran on without end.)"""
    duration = [] if "--duration" in args else ["--duration", "1"]
    proc = cli_here("sim", *args, *duration, "--out", tmp_path / "bag", "--quiet")
    assert_one_line_error(proc, words)
    assert not (tmp_path / "bag").exists()


def test_existing_out_is_kept(cli, tmp_path):
    (tmp_path / "bag").mkdir()
    proc = cli("sim", "--duration", "1", "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 2 and "--force" in proc.stderr
    assert list((tmp_path / "bag").iterdir()) == []


@pytest.mark.parametrize("name", list(PRESETS))
def test_every_preset_runs(name):
    sim = Simulation(preset(name))
    sim.run(2_000)
    assert np.isfinite(sim.pos).all() and sim.arena().n_beads >= 2


def test_paper_grid_is_the_papers_sweep():
    grid = paper_grid()
    assert len(grid) == 4 * 10 * 5 * 5
    assert {p.n_beads for p in grid} == {9, 18, 28, 37}
    assert {p.n_tracers for p in grid} == {50, 100, 250, 500, 600}
    kappas = sorted({p.kappa for p in grid})
    assert kappas[0] == 0.01 and kappas[-1] == 10.0 and len(kappas) == 10


def test_a_guard_stops_the_run_and_keeps_the_bag(cli, tmp_path):
    """dt = 1.26e-4 τ̃ is just past the bonds' Euler stability limit: the run blows up within
    a few hundred steps. The guard names the step and the bead in one line, the exit status is
    non-zero, and the bag holds every frame up to the fault, closed and readable."""
    import re

    proc = cli("sim", "--set", "dt=0.000126", "--set", "n_tracers=100", "--set",
               "record_every=0.00504", "--duration", "1", "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 2
    assert_one_line_error(proc, "blown-up overlap")
    fault = re.search(r"step (\d+) \(t = ([\d.]+) τ̃", proc.stderr)
    assert fault, proc.stderr
    assert (tmp_path / "bag" / "metadata.yaml").is_file()
    frames = list(BagFrames(tmp_path / "bag"))
    # A frame every round(0.005 / dt) = 40 steps (0.00504 τ̃, τ̃ = 1 s here): every one due
    # before the faulty step is in the bag, and none after it.
    frame_steps = round(0.005 / 0.000126)
    due = (int(fault[1]) - 1) // frame_steps + 1
    assert len(frames) == due >= 3, (len(frames), fault[0])
    assert f"keeps the {due} frame(s) recorded before it" in proc.stderr  # and the bar is gone
    assert [f.stamp_ns for f in frames] == [round(k * frame_steps * 0.000126e9)
                                            for k in range(due)]


def test_ctrl_c_says_what_was_kept_and_how_to_go_on(tmp_path):
    """Ctrl-C mid-run: exit 130 and one line naming the frames the bag keeps and the
    checkpoint that continues it (it said only "interrupted"); the bag holds those frames, and
    the checkpoint resumes at the time the line gives."""
    import os
    import re
    import signal
    import subprocess
    import time

    from support import CLI

    bag, checkpoint = tmp_path / "b", tmp_path / "c.npz"
    proc = subprocess.Popen([str(CLI), "sim", "--preset", "worm", "--duration", "100000",
                             "--out", str(bag), "--checkpoint", str(checkpoint)],
                            stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, PYTHONWARNINGS="ignore"))
    try:
        deadline = time.monotonic() + 120
        while not list(bag.glob("*.mcap")) and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(2.0)  # some frames
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()  # a run of 100 000 τ̃ must not outlive a failed test
        proc.wait()
    assert proc.returncode == 130, err
    line = err.strip().splitlines()[-1]
    found = re.fullmatch(rf"filament-lab sim: interrupted; {re.escape(str(bag))} keeps the "
                         r"(\d+) frame\(s\) recorded, to t = ([\d.e+]+) τ̃; --resume "
                         rf"{re.escape(str(checkpoint))} continues the run", line)
    assert found, line
    assert sum(1 for _ in BagFrames(bag)) == int(found[1]) >= 2
    assert Simulation.resume(checkpoint).time == pytest.approx(float(found[2]), rel=1e-3)


def test_a_record_interval_between_steps_is_rounded_and_said(cli, tmp_path):
    """record_every between two whole numbers of steps (0.00015 τ̃ at dt 1e-4: frames came
    every step while /arena said 0.00015, an outside read). Now it is rounded to the nearest
    (0.00026 → 3 steps), /arena and the frames agree, and a warning says so."""
    proc = cli("sim", "--set", "record_every=0.00026", "--set", "n_tracers=10", "--duration",
               "0.003", "--out", tmp_path / "b", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert "record_every 0.00026 τ̃ is not a whole number of steps dt = 0.0001 τ̃: frames " \
           "come every 0.0003 τ̃ (as /arena says)" in proc.stderr, proc.stderr
    frames = BagFrames(tmp_path / "b")
    stamps = [f.stamp_ns for f in frames]
    assert frames.arena.extra["record_every"] == pytest.approx(0.0003)
    assert len(stamps) == 11 and len(set(np.diff(stamps))) == 1
