"""`filament-lab sweep` on a Dask LocalCluster: every grid point runs, is recorded and
reprocessed."""

import csv
import json

import pytest
import yaml
from sim_node.sweep import SUMMARY_KEYS, SweepConfigError, expand, load_config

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
        assert row["n_frames"] == "5" and float(row["steps_per_s"]) > 0
        # Each row is its own run's summary (not a neighbour's), at its own grid point.
        summary = json.loads((tmp_path / "out" / row["name"] / "report" /
                              "summary.json").read_text())
        for key in SUMMARY_KEYS:
            assert row[key] == ("" if summary[key] is None else str(summary[key])), key
        kappa, seed = row["name"].removeprefix("kappa=").split("_seed=")
        assert float(row["kappa"]) == float(kappa) and int(row["seed"]) == int(seed)
        bag = yaml.safe_load((tmp_path / "out" / row["name"] / "bag" /
                              "metadata.yaml").read_text())
        assert bag["rosbag2_bagfile_information"]["message_count"] > 0
    lp = {r["name"]: float(r["lp_m"]) for r in rows}
    assert min(lp["kappa=5.0_seed=0"], lp["kappa=5.0_seed=1"]) > \
        max(lp["kappa=0.5_seed=0"], lp["kappa=0.5_seed=1"])  # stiffer, straighter
    again = cli("sweep", tmp_path / "sweep.yaml", "--quiet")
    assert again.returncode == 2 and "--force" in again.stderr


def test_expand_and_bad_configs(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(CONFIG.format(out=tmp_path / "o"))
    assert len(expand(load_config(path))) == 4
    cases = [("duration: 1\n", "missing key 'out'"),
             ("duration: 1\nout: x\ncolour: 3\n", "unknown keys colour"),
             ("duration: 1\nout: x\ngrid: {zeta: [1]}\n", "unknown parameter .zeta."),
             ("duration: -1\nout: x\n", "duration must be a positive"),
             ("duration: [1\n", "not valid YAML")]
    for text, words in cases:
        path.write_text(text)
        with pytest.raises(SweepConfigError, match=words):
            load_config(path)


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
    finally:
        for p in reversed(procs):
            p.terminate()
            p.wait(timeout=30)
    (tmp_path / "other.yaml").write_text(CONFIG.format(out=tmp_path / "other"))
    proc = cli("sweep", tmp_path / "other.yaml", "--scheduler", address, "--quiet")
    assert proc.returncode != 0 and "cannot reach the Dask scheduler" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert not (tmp_path / "other").exists()
