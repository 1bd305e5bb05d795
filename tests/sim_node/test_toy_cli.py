import csv
import json

import numpy as np
import pytest
from filament_lab_bags.reader import BagFrames
from scipy import ndimage
from support import assert_one_line_error, periodic_cluster_sizes


def test_csv_follows_the_design(cli, tmp_path):
    """The CSV's counts against scipy's periodic labelling of the grids in the bag written by
    the same run (not the model's own counter)."""
    proc = cli("toy", "--L", "100", "--nt", "800", "--w", "5", "--sweeps", "40", "--seed", "0",
               "--out", tmp_path / "toy.csv", "--bag", tmp_path / "bag", "--cell-m", "0.01")
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((tmp_path / "toy.csv").open()))
    assert list(rows[0]) == ["sweep", "mean_cluster_size", "n_clusters"]
    assert len(rows) == 41 and rows[0]["sweep"] == "0"
    frames = list(BagFrames(tmp_path / "bag"))
    assert len(frames) == len(rows)
    for row, frame in zip(rows, frames):
        cells = np.rint(frame.tracers / 0.01 + 49.5).astype(int)
        sizes = periodic_cluster_sizes(cells, 100)
        assert int(row["n_clusters"]) == len(sizes) and sizes.sum() == 800
        assert float(row["mean_cluster_size"]) == pytest.approx(sizes.mean(), rel=1e-8)
    again = cli("toy", "--sweeps", "40", "--out", tmp_path / "toy.csv")
    assert again.returncode != 0 and "--force" in again.stderr


def test_bag_reprocesses_to_the_grid_clusters(cli, tmp_path):
    proc = cli("toy", "--L", "60", "--nt", "300", "--w", "3", "--sweeps", "30", "--out",
               tmp_path / "toy.csv", "--bag", tmp_path / "bag", "--cell-m", "0.02")
    assert proc.returncode == 0, proc.stderr
    frames = BagFrames(tmp_path / "bag")
    grids = []
    for frame in frames:
        cells = np.rint(frame.tracers / 0.02 + 29.5).astype(int)
        grid = np.zeros((60, 60), bool)
        grid[cells[:, 0], cells[:, 1]] = True
        grids.append(ndimage.label(grid)[1])  # non-periodic 4-connectivity, as reprocess sees it
    assert frames.arena.system == "toy" and frames.arena.extra["W_cells"] == 7
    proc = cli("reprocess", tmp_path / "bag", "--out", tmp_path / "rep", "--quiet")
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((tmp_path / "rep" / "timeseries.csv").open()))
    assert [int(float(r["n_clusters"])) for r in rows] == grids
    assert [float(r["t"]) for r in rows] == list(range(31))
    assert json.loads((tmp_path / "rep" / "summary.json").read_text())["n_frames"] == 31


def test_bad_toy_input(cli_here, tmp_path):
    for args in (["--w", "0"], ["--nt", "-5"], ["--cell-m", "-1", "--bag", str(tmp_path / "b")]):
        proc = cli_here("toy", *args, "--out", tmp_path / "x.csv")
        assert_one_line_error(proc)
