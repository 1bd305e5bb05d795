"""`filament-lab compare`: geometry carried over, ℓ_p/ℓ_c matched by calibrating κ.

κ itself is not recoverable from short runs: at 60 τ̃ a κ = 3 robot bag reads ℓ_p/ℓ_c = 0.29
with one seed and 0.55 with another, and κ = 1.5 / 3 / 6 give 0.49 / 0.55 / 0.72. What compare
promises, and what is tested, is the dimensionless match.
"""

import json

import pytest
from support import assert_a_drawn_figure, assert_one_line_error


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
    # The matched run is 40 τ̃ of one seed: its ℓ_p/ℓ_c scatters as much as the bag's (0.29
    # against 0.55 between two seeds, above), so the run itself is held to 35 % and the
    # calibration, which averages, to 15 %.
    assert result["simulated"]["lp_over_lc"] == pytest.approx(target, rel=0.35)
    assert not any("no match" in w for w in result["warnings"]), result["warnings"]
    for name in ("measured/summary.json", "simulated/summary.json",
                 "simulated_bag/metadata.yaml"):
        assert (tmp_path / "cmp" / name).exists()
    assert_a_drawn_figure(tmp_path / "cmp" / "compare.png", data=("C0", "C3"), spanning=0.5)


def test_unmatchable_bag_is_one_line(cli, tmp_path, reference):
    proc = cli("toy", "--sweeps", "5", "--out", tmp_path / "t.csv", "--bag", tmp_path / "toy")
    assert proc.returncode == 0
    proc = cli("compare", tmp_path / "toy", "--out", tmp_path / "cmp")
    assert_one_line_error(proc, "does not fit")
    assert not (tmp_path / "cmp").exists()


def test_a_bag_of_the_tables_system_gets_its_kappa_from_the_table(cli, tmp_path, monkeypatch):
    """A bag of the paper's system (N = 18, κ = 10): compare reads κ off the calibration table
    (no calibration runs), within 30 %; ℓ_p/ℓ_c ∝ κ^0.85 there, so 300 τ̃ of bag pins κ that
    well. (Where ℓ_p/ℓ_c hardly depends on κ, κ ≤ 3 at N = 37, no method can.) The matched
    run, cut by --max-duration, says so in a warning, and the overlay has P(s). A crash in
    the last step (the overlay) of a --force run leaves the earlier output whole."""
    proc = cli("sim", "--preset", "paper", "--set", "kappa=10", "--set", "n_beads=18",
               "--set", "record_every=1",
               "--duration", "300", "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    proc = cli("compare", tmp_path / "bag", "--out", tmp_path / "cmp", "--max-duration", "30")
    assert proc.returncode == 0, proc.stderr
    result = json.loads((tmp_path / "cmp" / "compare.json").read_text())
    assert [h["source"] for h in result["kappa_calibration"]] == ["table"]
    assert 7.0 <= result["matched"]["kappa"] <= 13.0, result["kappa_calibration"]
    warning = [w for w in result["warnings"] if w.startswith("--max-duration 30 τ̃ covers")]
    assert len(warning) == 1 and f"filament-lab compare: warning: {warning[0]}" in proc.stderr
    start = json.loads((tmp_path / "cmp" / "simulated" / "summary.json").read_text())["psd"][
        "start"]
    assert sum(start["counts"]) > 0

    from filament_lab import compare as module

    # A matched run whose ℓ_p/ℓ_c comes out 3× the bag's (as a bag too short to measure
    # ℓ_p/ℓ_c gives): said in a warning, not passed off as a match.
    measure = module._measure

    def off(params, duration, work):
        got = measure(params, duration, work)
        if work.name == "simulated" and got["lp_over_lc"]:
            got = {**got, "lp_over_lc": 3 * result["measured"]["lp_over_lc"]}
        return got

    monkeypatch.setattr(module, "_measure", off)
    mismatched = module.compare(tmp_path / "bag", tmp_path / "cmp3", max_duration=10)
    assert [w for w in mismatched["warnings"] if "no match" in w] == [
        f"the matched run's ℓ_p/ℓ_c {3 * result['measured']['lp_over_lc']:.3g} is 3× the "
        f"bag's {result['measured']['lp_over_lc']:.3g}: no match (a bag of "
        f"{result['measured']['n_frames']} frame(s) may be too short to measure ℓ_p/ℓ_c)"]
    monkeypatch.setattr(module, "_measure", measure)

    def crash(out):
        raise RuntimeError("the overlay crashed")

    monkeypatch.setattr(module, "_overlay", crash)
    before = (tmp_path / "cmp" / "compare.json").read_text()
    with pytest.raises(RuntimeError, match="the overlay crashed"):
        module.compare(tmp_path / "bag", tmp_path / "cmp", force=True, max_duration=30)
    assert (tmp_path / "cmp" / "compare.json").read_text() == before
    assert (tmp_path / "cmp" / "compare.png").is_file()


def test_a_bag_without_lp_is_refused_not_run_at_some_kappa(cli, tmp_path, reference):
    """The glide bag's straight chain has no measurable ℓ_p/ℓ_c (null): compare used to run at
    κ = 1 and write an empty kappa_calibration; it now refuses, in one line, and writes
    nothing."""
    proc = cli("compare", reference / "glide", "--out", tmp_path / "cmp")
    assert_one_line_error(proc, "ℓ_p/ℓ_c cannot be measured from the bag")
    assert not (tmp_path / "cmp").exists()
