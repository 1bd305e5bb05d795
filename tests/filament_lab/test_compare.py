"""`filament-lab compare`: geometry carried over, ℓ_p/ℓ_c matched by calibrating κ.

κ itself is not recoverable from short runs: at 60 τ̃ a κ = 3 robot bag reads ℓ_p/ℓ_c = 0.29
with one seed and 0.55 with another, and κ = 1.5 / 3 / 6 give 0.49 / 0.55 / 0.72. What compare
promises, and what is tested, is the dimensionless match.
"""

import json

import pytest
from support import assert_one_line_error


def test_matches_geometry_and_lp_over_lc(cli, tmp_path):
    proc = cli("sim", "--preset", "robot", "--set", "kappa=3", "--set", "record_every=0.5",
               "--duration", "60", "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    proc = cli("compare", tmp_path / "bag", "--out", tmp_path / "cmp", "--max-duration", "40")
    assert proc.returncode == 0, proc.stderr
    result = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    matched = result["matched"]
    assert matched["n_beads"] == 10 and matched["n_tracers"] == 120
    assert matched["arena_diameter"] == pytest.approx(1.2 / 0.045)
    assert matched["tracer_diameter"] == pytest.approx(0.020 / 0.045)
    target = result["measured"]["lp_over_lc"]
    best = min(abs(h["lp_over_lc"] / target - 1) for h in result["kappa_calibration"])
    assert best < 0.15
    assert result["simulated"]["lp_over_lc"] == pytest.approx(target, rel=0.35)
    for name in ("compare.png", "measured/summary.json", "simulated/summary.json",
                 "simulated_bag/metadata.yaml"):
        assert (tmp_path / "cmp" / name).exists()


def test_unmatchable_bag_is_one_line(cli, tmp_path, reference):
    proc = cli("toy", "--sweeps", "5", "--out", tmp_path / "t.csv", "--bag", tmp_path / "toy")
    assert proc.returncode == 0
    proc = cli("compare", tmp_path / "toy", "--out", tmp_path / "cmp")
    assert_one_line_error(proc, "does not fit")
    assert not (tmp_path / "cmp").exists()
