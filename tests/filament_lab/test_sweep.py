"""`filament-lab sweep` on a Dask LocalCluster: every grid point runs, is recorded and
reprocessed."""

import csv
import json

import pytest
import yaml
from filament_lab.sweep import SUMMARY_KEYS, SweepConfigError, expand, load_config
from filament_lab_analysis.summary import RunSummary
from support import ROOT

CONFIG = """
preset: paper
duration: 1
out: {out}
replicas: 2
set:
  n_tracers: 40
  record_every: 0.25
grid:
  kappa: [0.5, 5.0]
"""


def test_sweep_runs_every_point(cli, tmp_path):
    (tmp_path / "sweep.yaml").write_text(CONFIG.format(out=tmp_path / "out"))
    proc = cli("sweep", tmp_path / "sweep.yaml", "--quiet")
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((tmp_path / "out" / "sweep.csv").open()))
    assert sorted(r["name"] for r in rows) == ["kappa=0.5_seed=0", "kappa=0.5_seed=1",
                                               "kappa=5.0_seed=0", "kappa=5.0_seed=1"]
    for row in rows:
        assert row["n_frames"] == "5" and float(row["duration_tau"]) == 1.0
        # 10 000 steps of dt = 1e-4 in less than the run's whole wall time (which also holds
        # the bag and the reprocess): the rate is at least 10 000 / wall_s.
        assert 10_000 / float(row["wall_s"]) <= float(row["steps_per_s"]) < 1e7, row
        # Each row is its own run's summary (not a neighbour's), at its own grid point.
        summary = json.loads((tmp_path / "out" / row["name"] / "report" /
                              "summary.json").read_text())
        record = RunSummary.from_dict(summary)
        for key in SUMMARY_KEYS:
            value = getattr(record, key)
            assert row[key] == ("" if value is None else str(value)), key
        kappa, seed = row["name"].removeprefix("kappa=").split("_seed=")
        assert float(row["kappa"]) == float(kappa) and int(row["seed"]) == int(seed)
        bag = yaml.safe_load((tmp_path / "out" / row["name"] / "bag" /
                              "metadata.yaml").read_text())
        assert bag["rosbag2_bagfile_information"]["message_count"] > 0
    # Stiffer, straighter: over the runs whose ℓ_p is given (1 τ̃ of a chain that starts
    # straight can be withheld by the goodness-of-fit rule, docs/analysis.md).
    lp = {r["name"]: float(r["lp_m"]) for r in rows if r["lp_m"]}
    stiff = [v for k, v in lp.items() if k.startswith("kappa=5.0")]
    soft = [v for k, v in lp.items() if k.startswith("kappa=0.5")]
    assert stiff and soft and min(stiff) > max(soft), lp
    # The same command again continues: nothing to run, the table unchanged.
    before = (tmp_path / "out" / "sweep.csv").read_text()
    again = cli("sweep", tmp_path / "sweep.yaml", "--quiet")
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "out" / "sweep.csv").read_text() == before
    # A changed base is refused and names what changed; --force starts over.
    (tmp_path / "sweep.yaml").write_text(CONFIG.format(out=tmp_path / "out")
                                         .replace("duration: 1", "duration: 2"))
    changed = cli("sweep", tmp_path / "sweep.yaml", "--quiet")
    assert changed.returncode == 2 and "duration 1 → 2" in changed.stderr
    assert "--force" in changed.stderr and len(changed.stderr.strip().splitlines()) == 1
    assert (tmp_path / "out" / "sweep.csv").read_text() == before
    # So is a changed `set:` (a fault that took it as the same base passed every test).
    (tmp_path / "sweep.yaml").write_text(CONFIG.format(out=tmp_path / "out")
                                         .replace("n_tracers: 40", "n_tracers: 41"))
    changed = cli("sweep", tmp_path / "sweep.yaml", "--quiet")
    assert changed.returncode == 2, changed.stderr
    assert ('set {"n_tracers": 40, "record_every": 0.25} → {"n_tracers": 41, '
            '"record_every": 0.25}') in changed.stderr
    assert (tmp_path / "out" / "sweep.csv").read_text() == before


def test_expand_and_bad_configs(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(CONFIG.format(out=tmp_path / "o"))
    assert len(expand(load_config(path))) == 4
    path.write_text("duration: 2e1\nout: x\ngrid: {kappa: [1e-2, 1e1]}\n")  # YAML 1.2 numbers
    config = load_config(path)
    assert config["duration"] == 20.0 and config["grid"]["kappa"] == [0.01, 10.0]
    cases = [("duration: 1\n", "missing key 'out'"),
             ("duration: 1\nout: x\ncolour: 3\n", "unknown keys colour"),
             ("duration: 1\nout: x\ngrid: {zeta: [1]}\n", "unknown parameter .zeta."),
             ("duration: -1\nout: x\n", "duration must be a positive"),
             ("duration: [1\n", "not valid YAML"),
             ("duration: 1\nout: x\ngrid: {kappa: [abc, 2]}\n",
              "kappa must be a finite number, got 'abc'"),
             ("duration: 1\nout: x\ngrid: {kappa: [-1]}\n", "kappa must be non-negative"),
             ("duration: 1\nout: x\ngrid: {n_tracers: [100000]}\n", "do not fit"),
             ("duration: 1\nout: x\ngrid: {n_beads: [2.5]}\n",
              "n_beads must be a whole number, got 2.5"),
             ("duration: 1\nout: x\nuntil_plateau: {max_duration: 0.5}\n", "at least duration"),
             ("duration: 1\nout: x\nuntil_plateau: {max: 5}\n", "takes max_duration"),
             ("duration: 1\nout: x\ncheckpoint_every: 0\n", "checkpoint_every must be"),
             ("model: sweeping\nduration: 1.5\nout: x\n", "whole number of sweeps"),
             ("model: sweeping\nduration: 10\nout: x\ngrid: {kappa: [1]}\n",
              "unknown parameter 'kappa' of the sweeping"),
             ("model: sweeping\nduration: 10\nout: x\ngrid: {w: [60]}\n",
              "run w=60_seed=0: need L >= 3"),
             ("model: ants\nduration: 1\nout: x\n", "model must be bd"),
             ("duration: 1\nout: x\ngrid: {kappa: [1, 1.0]}\n", "grid 'kappa' names a value twice"),
             ("duration: 1\nout: x\nset: {kappa: 1}\ngrid: {kappa: [2]}\n", "in both set and grid"),
             ("duration: 1\nout: x\nset: {seed: 5}\n", "seed goes in grid"),
             ("duration: 1\nout: x\ngrid: {seed: [-5]}\n", "seed must be from 0"),
             ("duration: 0.00001\nout: x\n", "at least one time step"),
             ("duration: 1\nout: x\ngrid: {kappa: ['1e-3']}\n",
              "kappa must be a finite number, got '1e-3'"),
             ("model: sweeping\nduration: 10\nout: x\nset: {L: 100000000}\n", "4096"),
             ("model: sweeping\nduration: 10\nout: x\ngrid: {seed: [99999999999999999999999]}\n",
              "seed must be in 0"),
             ("model: sweeping\npreset: paper\nduration: 10\nout: x\n", "preset is for"),
             ("duration: 1\nout: x\ngrid: {preset: [robot, atlas_nope]}\n",
              "unknown preset 'atlas_nope'"),
             ("duration: 1\nout: x\ngrid: {preset: [robot, 3]}\n",
              "grid: preset must be a preset's name, got 3"),
             ("duration: 1\nout: x\ngrid: {preset: [robot, robot]}\n",
              "grid 'preset' names a value twice")]
    for text, words in cases:
        path.write_text(text)
        with pytest.raises(SweepConfigError, match=words):
            load_config(path)


def test_a_grid_over_presets_starts_each_run_from_its_own(tmp_path):
    """The design atlas (sweeps/atlas.yaml): each run's base is its preset, the other keys
    override it, and the preset is no override (run.json and the worker read it as base)."""
    from filament_lab_sim.presets import preset

    path = tmp_path / "s.yaml"
    path.write_text("preset: paper\nduration: 1\nout: x\nreplicas: 2\nset: {record_every: 1}\n"
                    "grid: {preset: [atlas_linear, atlas_scoop], kappa: [3.0]}\n")
    runs = expand(load_config(path))
    assert [(r["name"], r["preset"]) for r in runs] == [
        ("preset=atlas_linear_kappa=3.0_seed=0", "atlas_linear"),
        ("preset=atlas_linear_kappa=3.0_seed=1", "atlas_linear"),
        ("preset=atlas_scoop_kappa=3.0_seed=0", "atlas_scoop"),
        ("preset=atlas_scoop_kappa=3.0_seed=1", "atlas_scoop")]
    assert all(r["overrides"] == {"record_every": 1.0, "kappa": 3.0, "seed": r["overrides"]["seed"]}
               for r in runs)
    scoop = preset("atlas_scoop").with_updates(runs[2]["overrides"]).validate()
    assert scoop.topology == "scoop" and scoop.kappa == 3.0 and scoop.n_tracers == 120
    assert len(expand(load_config(ROOT / "sweeps" / "atlas.yaml"))) == 18
    # sweep.csv names each run's preset: figures groups runs by their columns, and the
    # atlas's linear chain, snakes and scoop share N, κ and N_t.
    from filament_lab.sweep import write_tables

    config = load_config(path)
    config["out"] = str(tmp_path)
    write_tables(config, runs, {r["name"]: {"system": "sim"} for r in runs})
    rows = list(csv.DictReader((tmp_path / "sweep.csv").open()))
    assert [row["preset"] for row in rows] == [r["preset"] for r in runs]


def test_sweep_on_a_separately_started_scheduler(cli, tmp_path):
    """`--scheduler` with a real `dask scheduler` and one `dask worker` process, as on a
    cluster: every point runs there. An unreachable scheduler is one line and creates nothing."""
    import socket
    import subprocess
    import sys
    import time
    from pathlib import Path

    dask = str(Path(sys.executable).with_name("dask"))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        time.sleep(2.0)
        procs.append(subprocess.Popen([dask, "worker", address, "--nthreads", "1",
                                       "--nworkers", "1", "--no-dashboard"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        config = CONFIG.format(out=tmp_path / "out").replace("replicas: 2", "replicas: 1")
        (tmp_path / "sweep.yaml").write_text(config)
        proc = cli("sweep", tmp_path / "sweep.yaml", "--scheduler", address, "--quiet")
        assert proc.returncode == 0, proc.stderr
        rows = list(csv.DictReader((tmp_path / "out" / "sweep.csv").open()))
        assert sorted(r["name"] for r in rows) == ["kappa=0.5_seed=0", "kappa=5.0_seed=0"]
        # The scheduler's own log: both runs were computed there (a sweep that reached the
        # scheduler and then ran on a private cluster left it empty).
        from distributed import Client

        with Client(address, timeout="10s") as client:
            computed = client.run_on_scheduler(lambda dask_scheduler: sorted(
                str(entry[0]).rsplit("-", 1)[0] for entry in dask_scheduler.transition_log
                if entry[2] == "memory"))
        assert computed == ["run-kappa=0.5_seed=0", "run-kappa=5.0_seed=0"], computed
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)
    (tmp_path / "other.yaml").write_text(CONFIG.format(out=tmp_path / "other"))
    proc = cli("sweep", tmp_path / "other.yaml", "--scheduler", address, "--quiet")
    assert proc.returncode != 0 and "cannot reach the Dask scheduler" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert not (tmp_path / "other").exists()


def test_bad_values_leave_nothing_behind(cli, tmp_path):
    """Every value is checked before a worker starts or a folder is made: one line, exit 2."""
    for grid in ("kappa: [abc, 2]", "kappa: [-1]", "n_tracers: [100000]", "n_beads: [2.5]"):
        (tmp_path / "s.yaml").write_text(f"duration: 1\nout: {tmp_path / 'out'}\n"
                                         f"grid:\n  {grid}\n")
        proc = cli("sweep", tmp_path / "s.yaml", "--quiet")
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
        assert "Traceback" not in proc.stderr and not (tmp_path / "out").exists()


def test_a_run_that_fails_on_a_worker_is_one_line_and_a_non_zero_exit(cli, tmp_path):
    """A run the engine's guards stop (f_p = 10⁶ blows the bonds apart) is named in one line;
    the other runs finish and are in the table; the sweep exits non-zero."""
    (tmp_path / "s.yaml").write_text(
        f"duration: 0.5\nout: {tmp_path / 'out'}\nset: {{n_tracers: 20, record_every: 0.1}}\n"
        "grid:\n  f_p: [1.0, 1000000.0]\n")
    proc = cli("sweep", tmp_path / "s.yaml", "--quiet")
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith("filament-lab sweep: run f_p=1000000.0_seed=0 failed: step ")
    assert "1 of 2 runs failed" in lines[1]
    rows = list(csv.DictReader((tmp_path / "out" / "sweep.csv").open()))
    assert [r["name"] for r in rows] == ["f_p=1.0_seed=0"]


def test_dry_run_lists_the_runs_and_creates_nothing(cli, tmp_path):
    from filament_lab.sweep import write_tables
    from filament_lab.sweep_run import run_point

    out = tmp_path / "out"
    (tmp_path / "s.yaml").write_text(CONFIG.format(out=out))
    proc = cli("sweep", tmp_path / "s.yaml", "--dry-run")
    assert proc.returncode == 0, proc.stderr
    assert not out.exists()
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("4 runs in ") and "0 finished" in lines[0]
    assert sum("to run, 1 τ̃" in line for line in lines) == 4
    assert "n_tracers=40:" in proc.stdout and "steps/s" in proc.stdout
    assert "core-hours" in lines[-1]
    # One finished run and one cut off after its first checkpoint are seen as such.
    config = load_config(tmp_path / "s.yaml")
    specs = {s["name"]: s for s in expand(config)}
    out.mkdir()
    write_tables(config, list(specs.values()), {})  # a sweep's folder, as the driver makes it
    run_point(specs["kappa=0.5_seed=0"], str(out / "kappa=0.5_seed=0"))
    cut = dict(specs["kappa=5.0_seed=1"], checkpoint_every=0.5)
    run_point(cut, str(out / "kappa=5.0_seed=1"))
    (out / "kappa=5.0_seed=1" / "result.json").unlink()
    (out / "kappa=5.0_seed=1" / "checkpoint-0002.npz").rename(
        out / "kappa=5.0_seed=1" / "checkpoint-0001.npz")  # as if killed after segment 1
    proc = cli("sweep", tmp_path / "s.yaml", "--dry-run")
    assert "1 finished" in proc.stdout.splitlines()[0], proc.stdout
    assert "kappa=0.5_seed=0  finished" in proc.stdout
    assert "kappa=5.0_seed=1  cut off at 1 τ̃" in proc.stdout


def test_dry_run_hours_add_up_from_its_own_speeds(tmp_path):
    """The estimate is the listed steps at the printed speeds times the long-run factor, and
    the workers' hours are the core-hours over workers × the measured parallel efficiency
    (the core-hours halved, put in, fails)."""
    import re

    from filament_lab.sweep_estimate import LONG_RUN_FACTOR, PARALLEL_EFFICIENCY, dry_run

    (tmp_path / "s.yaml").write_text(CONFIG.format(out=tmp_path / "out").replace(
        "duration: 1", "duration: 100000"))
    config = load_config(tmp_path / "s.yaml")
    lines = dry_run(config, workers=2)
    speed = float(re.search(r"n_tracers=40: ([\d,]+) steps/s", "\n".join(lines))[1]
                  .replace(",", ""))
    core_h = 4 * 100_000 / 1e-4 / speed * LONG_RUN_FACTOR / 3600
    found = re.search(r"estimate: ([\d.]+) core-hours .*; ([\d.]+) h on 2 workers", lines[-1])
    assert found, lines[-1]
    assert float(found[1]) == pytest.approx(core_h, rel=0.05)
    assert float(found[2]) == pytest.approx(core_h / (2 * PARALLEL_EFFICIENCY), rel=0.05)
    # One worker: its hours are its own core-hours (a second speed sample, so compared with
    # what that sample printed, not with the first one's: a loaded machine halves either).
    lines = dry_run(config, workers=1)
    one = re.search(r"estimate: ([\d.]+) core-hours .*; ([\d.]+) h on 1 worker ", lines[-1])
    assert one, lines[-1]
    assert float(one[2]) == pytest.approx(float(one[1]), rel=0.05)


def test_the_sweeping_model_sweeps_with_the_same_table(cli, tmp_path):
    from filament_lab_sim.sweeping import run_sweeping

    (tmp_path / "s.yaml").write_text(
        f"model: sweeping\nduration: 2000\nout: {tmp_path / 'out'}\nreplicas: 2\n"
        "set: {L: 60, n_tracers: 300}\ngrid:\n  w: [1, 3]\n")
    proc = cli("sweep", tmp_path / "s.yaml", "--quiet")
    assert proc.returncode == 0, proc.stderr
    rows = {r["name"]: r for r in csv.DictReader((tmp_path / "out" / "sweep.csv").open())}
    assert sorted(rows) == ["w=1_seed=0", "w=1_seed=1", "w=3_seed=0", "w=3_seed=1"]
    for name, row in rows.items():
        w, seed = (int(v) for v in name.removeprefix("w=").split("_seed="))
        assert float(row["W_over_D"]) == (2 * w + 1) / 60
        direct = run_sweeping(L=60, n_tracers=300, w=w, n_sweeps=2000, seed=seed)
        assert float(row["mean_size_last"]) == pytest.approx(direct.mean_cluster_size[-1])
        assert row["saturated"] == "True" and float(row["s_L_err"]) <= 0.25 * float(row["s_L"])
    assert min(float(rows[f"w=3_seed={k}"]["s_L"]) for k in (0, 1)) > \
        max(float(rows[f"w=1_seed={k}"]["s_L"]) for k in (0, 1))  # wider sweeps collect more


def test_thin_timeseries_keeps_every_kth_row_the_start_and_the_last(tmp_path):
    from filament_lab.sweep_run import thin_timeseries

    (tmp_path / "timeseries.csv").write_text("t,x\n" + "".join(f"{k},{k * k}\n"
                                                             for k in range(2501)))
    rows = (thin_timeseries(tmp_path, rows=1000)).read_text().splitlines()
    t = [int(r.split(",")[0]) for r in rows[1:]]
    assert rows[0] == "t,x" and rows[1] == "0,0" and rows[-1] == "2500,6250000"
    assert t == sorted(set(t)) and len(t) <= 1000
    assert set(range(0, 2501, 5)) <= set(t)  # ⌈2501/600⌉ = 5: every fifth row …
    assert set(range(40)) <= set(t)  # … and the start, frame by frame (geometric spacing)
    assert sum(k > 1250 for k in t) < 300  # the late half is not kept whole


def test_force_never_deletes_more_than_a_sweep(cli, tmp_path):
    """--force replaces a sweep, never the folder it runs in, one above it, or the sweep
    file's own folder; a bad scheduler address is one line."""
    work = tmp_path / "work"
    work.mkdir()
    (work / "notes.txt").write_text("keep me")
    small = "model: sweeping\nduration: 5\nset: {L: 30, n_tracers: 20}\nout: "
    (work / "s.yaml").write_text(small + ".\n")
    proc = cli("sweep", "s.yaml", "--force", "--quiet", cwd=work)
    assert proc.returncode == 2 and "not replaced even with --force" in proc.stderr, proc.stderr
    assert (work / "notes.txt").exists() and (work / "s.yaml").exists()
    (work / "s.yaml").write_text(small + "..\n")
    proc = cli("sweep", "s.yaml", "--force", "--dry-run", cwd=work)
    assert proc.returncode == 2 and "not replaced even with --force" in proc.stderr
    (work / "inner").mkdir()
    (work / "inner" / "s.yaml").write_text("model: sweeping\nduration: 5\nout: inner\n")
    proc = cli("sweep", "inner/s.yaml", "--force", "--quiet", cwd=work)
    assert proc.returncode == 2 and "holds the input" in proc.stderr, proc.stderr
    assert (work / "inner" / "s.yaml").exists()
    (work / "ok.yaml").write_text(small + "o\n")
    proc = cli("sweep", "ok.yaml", "--scheduler", "garbage", "--quiet", cwd=work)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "cannot reach the Dask scheduler garbage" in proc.stderr
    assert not (work / "o").exists()


def test_dry_run_refuses_what_the_run_would_refuse(cli, tmp_path):
    config = "model: sweeping\nduration: {d}\nout: {out}\nset: {{L: 30, n_tracers: 20}}\n"
    (tmp_path / "s.yaml").write_text(config.format(d=5, out=tmp_path / "o"))
    assert cli("sweep", tmp_path / "s.yaml", "--quiet").returncode == 0
    (tmp_path / "s.yaml").write_text(config.format(d=6, out=tmp_path / "o"))
    proc = cli("sweep", tmp_path / "s.yaml", "--dry-run")
    assert proc.returncode == 2 and "duration 5 → 6" in proc.stderr
