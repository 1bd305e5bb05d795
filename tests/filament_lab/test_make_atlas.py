"""sweeps/make_atlas.py: the design atlas table and the paper's ranking, on a hand-made
sweep.csv whose answers are known, and every claim's words against the paper's .tex."""

import csv
import importlib.util

import numpy as np
import pytest
from scipy import stats
from support import ROOT

spec = importlib.util.spec_from_file_location("make_atlas", ROOT / "sweeps" / "make_atlas.py")
make_atlas = importlib.util.module_from_spec(spec)
spec.loader.exec_module(make_atlas)
TEX = ROOT.parent / "shared" / "paper" / "collecting-particles-active-filaments.tex"


def _sweep(tmp_path, runs):
    columns = ["name", "preset", "seed", "saturated", "s_L", "s_norm_L", "W_over_D",
               "tau_over_t_star"]
    with (tmp_path / "sweep.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for i, (preset, saturated, s_L, W) in enumerate(runs):
            w.writerow([f"preset={preset}_seed={i}", preset, i, saturated, s_L,
                        "" if s_L == "" else s_L / 120, W, 30.0])
    return tmp_path


def test_the_table_and_the_verdicts(tmp_path):
    linear = [("atlas_linear", "True", 3.6, 0.15), ("atlas_linear", "True", 3.8, 0.16),
              ("atlas_linear", "True", 3.7, 0.14)]
    tail = [("atlas_split_tail", "True", 4.0, 0.20), ("atlas_split_tail", "True", 4.4, 0.22),
            ("atlas_split_tail", "False", "", 0.21)]  # unsaturated: W counts, s_L does not
    star = [("atlas_starfish", "True", 1.0, 0.15), ("atlas_starfish", "True", 1.2, 0.13)]
    snake = [("atlas_snake_heavy", "True", 3.7, 0.13), ("atlas_snake_heavy", "True", 3.5, 0.17)]
    folder = _sweep(tmp_path, linear + tail + star + snake)
    designs = make_atlas.load(folder)
    table = {r["design"]: r for r in make_atlas.summarise(designs)}
    assert table["atlas_split_tail"]["runs"] == 3 and table["atlas_split_tail"]["saturated"] == 2
    s_L = table["atlas_split_tail"]["s_L"]
    assert (s_L["n"], s_L["mean"]) == (2, pytest.approx(4.2))
    assert s_L["sd"] == pytest.approx(np.std([4.0, 4.4], ddof=1))
    W = table["atlas_split_tail"]["W_over_D"]
    assert (W["n"], W["mean"]) == (3, pytest.approx(0.21))
    verdicts = {v["design"]: v for v in make_atlas.verdicts(designs)}
    expected = stats.ttest_ind([0.20, 0.22, 0.21], [0.15, 0.16, 0.14], equal_var=False)
    low, high = expected.confidence_interval(0.95)
    assert verdicts["atlas_split_tail"]["difference"]["ci95"] == pytest.approx([low, high])
    assert verdicts["atlas_split_tail"]["verdict"] == "holds"
    assert verdicts["atlas_starfish"]["verdict"] == "holds"  # collects less
    assert verdicts["atlas_snake_heavy"]["verdict"] == "not resolved by the seeds"
    assert verdicts["atlas_snake_slow"]["verdict"] == "not measured"
    make_atlas.write(list(table.values()), list(verdicts.values()), tmp_path)
    md = (tmp_path / "atlas.md").read_text()
    assert "| atlas_split_tail | 3 | 2 | 4.2 ± 0.28 (2) |" in md
    rows = list(csv.DictReader((tmp_path / "atlas.csv").open()))
    assert [r["design"] for r in rows] == ["atlas_linear", "atlas_split_tail",
                                           "atlas_starfish", "atlas_snake_heavy"]


def test_a_sweep_without_presets_is_refused(tmp_path):
    (tmp_path / "sweep.csv").write_text("name,kappa\nx,1\n")
    with pytest.raises(SystemExit, match="no preset column"):
        make_atlas.load(tmp_path)


@pytest.mark.skipif(not TEX.is_file(), reason="the paper's .tex is not beside the checkout")
def test_every_claim_is_on_its_line_of_the_paper():
    lines = TEX.read_text(encoding="utf-8").splitlines()
    for design, _, _, words, line in make_atlas.CLAIMS:
        assert words in lines[line - 1], (design, line)
