"""The κ → ℓ_p/ℓ_c table: an exact small case, the committed table against the committed sweep,
and the interpolation against a simulation at a κ the table does not hold."""

import csv
from pathlib import Path

import numpy as np
import pytest
from filament_lab.calibration import COLUMNS, TABLE, Calibration, table_rows

ROOT = Path(__file__).parents[2]


def _table(tmp_path, rows):
    path = tmp_path / "t.csv"
    with path.open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=COLUMNS)
        writer.writeheader()
        for n, k, lp in rows:
            writer.writerow({"n_beads": n, "kappa": k, "lp_over_lc": lp, "arena_diameter": 50,
                             "n_tracers": 600, "tracer_diameter": 0.5, "duration_tau": 1000})
    return Calibration.load(path)


def test_exact_small_case(tmp_path):
    # N = 10: ℓ_p/ℓ_c = κ/10 exactly on a log grid, with one non-monotone point (0.25 at κ = 3
    # below 0.2 at κ = 2 is noise: the curve is made non-decreasing). N = 20: half of it.
    table = _table(tmp_path, [(10, 1, 0.1), (10, 2, 0.2), (10, 3, 0.15), (10, 4, 0.4),
                              (20, 1, 0.05), (20, 2, 0.1), (20, 4, 0.2)])
    assert table.curves[10][1].tolist() == [0.1, 0.2, 0.2, 0.4]
    assert table.lp_over_lc(n_beads=10, kappa=np.sqrt(2)) == pytest.approx(np.sqrt(2) / 10)
    assert table.kappa_for(n_beads=10, lp_over_lc=0.3).kappa == pytest.approx(
        np.exp(np.interp(np.log(0.3), np.log([0.2, 0.4]), np.log([3, 4]))), rel=1e-6)
    # N = 15 is halfway: log κ halfway between the two lengths' answers.
    k10 = table.kappa_for(n_beads=10, lp_over_lc=0.15).kappa
    k20 = table.kappa_for(n_beads=20, lp_over_lc=0.15).kappa
    assert k10 == pytest.approx(1.5) and k20 == pytest.approx(3.0, rel=1e-6)
    choice = table.kappa_for(n_beads=15, lp_over_lc=0.15)
    assert choice.kappa == pytest.approx(np.sqrt(k10 * k20)) and choice.note is None
    assert table.lp_over_lc(n_beads=15, kappa=2) == pytest.approx(np.sqrt(0.2 * 0.1))
    low = table.kappa_for(n_beads=10, lp_over_lc=0.01)
    assert low.kappa == pytest.approx(1) and "below the most flexible" in low.note
    high = table.kappa_for(n_beads=20, lp_over_lc=5)
    assert high.kappa == pytest.approx(4) and "above the stiffest" in high.note
    assert "outside the table" in table.kappa_for(n_beads=40, lp_over_lc=0.1).note


def test_the_packaged_table_is_the_committed_sweep():
    rows = table_rows(ROOT / "sweeps" / "calibration" / "sweep.csv")
    with TABLE.open() as stream:
        packaged = list(csv.DictReader(stream))
    assert len(packaged) == len(rows) == 28
    for mine, theirs in zip(rows, packaged):
        assert {k: float(v) for k, v in theirs.items()} == pytest.approx(mine)
    table = Calibration.load()
    assert sorted(table.curves) == [9, 18, 28, 37]
    for _, lp in table.curves.values():
        assert lp[-1] > 3 * lp[0]  # stiffer filaments are straighter, at every length


def test_interpolation_against_a_run_the_table_does_not_hold(tmp_path):
    """N = 18 at κ = 5.5 (between the table's 3 and 10), 600 τ̃ of the paper's system: the
    simulated ℓ_p/ℓ_c is within 25 % of the interpolated one (runs of this length scatter by
    about 10 %)."""
    from filament_lab_analysis.reprocess import reprocess
    from filament_lab_bags.writer import BagWriter
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import Simulation, record

    params = preset("paper").with_updates({"n_beads": 18, "kappa": 5.5, "record_every": 1.0,
                                            "seed": 7})
    sim = Simulation(params)
    with BagWriter(tmp_path / "bag", arena=sim.arena()) as bag:
        record(sim, bag, duration=600)
    measured = reprocess(tmp_path / "bag", tmp_path / "r", progress=False, report=False)
    expected = Calibration.load().lp_over_lc(n_beads=18, kappa=5.5)
    assert measured["lp_over_lc"] == pytest.approx(expected, rel=0.25)


def test_an_n_off_the_midpoint_and_rows_out_of_order(tmp_path):
    """N = 12 lies a fifth of the way from 10 to 20: log κ and log ℓ_p/ℓ_c are weighted 0.8
    toward N = 10 (a reversed weight would give 0.2). The rows come shuffled in κ: they are
    sorted before the curve is made non-decreasing (unsorted, 0.15 at κ = 3 would lift κ = 1)."""
    table = _table(tmp_path, [(10, 4, 0.4), (10, 1, 0.1), (20, 2, 0.1), (10, 3, 0.15),
                              (20, 4, 0.2), (10, 2, 0.2), (20, 1, 0.05)])
    assert table.curves[10][0].tolist() == [1, 2, 3, 4]
    assert table.curves[10][1].tolist() == [0.1, 0.2, 0.2, 0.4]
    k10 = table.kappa_for(n_beads=10, lp_over_lc=0.15).kappa  # 1.5
    k20 = table.kappa_for(n_beads=20, lp_over_lc=0.15).kappa  # 3.0
    choice = table.kappa_for(n_beads=12, lp_over_lc=0.15)
    assert choice.kappa == pytest.approx(np.exp(0.8 * np.log(k10) + 0.2 * np.log(k20)))
    assert table.lp_over_lc(n_beads=12, kappa=2) == pytest.approx(
        np.exp(0.8 * np.log(0.2) + 0.2 * np.log(0.1)))
