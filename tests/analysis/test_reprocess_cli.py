"""Bad input to `filament-lab reprocess`: one clear line, non-zero exit, nothing overwritten."""

import json

import pytest
from filament_lab_bags.reader import BagFrames
from support import REFERENCE, assert_one_line_error, copy_bag


def test_missing_and_not_a_bag(cli_here, tmp_path):
    assert_one_line_error(cli_here("reprocess", tmp_path / "nope", "--out", tmp_path / "o"),
                          "no such file")
    (tmp_path / "x.mcap").write_text("not an mcap")
    assert_one_line_error(cli_here("reprocess", tmp_path / "x.mcap", "--out", tmp_path / "o"),
                    "not an MCAP file")
    assert not (tmp_path / "o").exists()


def test_existing_out_needs_force(cli_here, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    assert_one_line_error(cli_here("reprocess", REFERENCE / "glide", "--out", out), "--force")
    assert (out / "keep.txt").read_text() == "mine"
    # --force replaces an earlier output (a summary.json in it), never a folder of other things
    assert_one_line_error(cli_here("reprocess", REFERENCE / "glide", "--out", out, "--force"),
                          "not an earlier output (no summary.json)")
    assert (out / "keep.txt").read_text() == "mine"
    (out / "summary.json").write_text("{}")
    proc = cli_here("reprocess", REFERENCE / "glide", "--out", out, "--force", "--no-report")
    assert proc.returncode == 0, proc.stderr
    assert not (out / "keep.txt").exists() and (out / "summary.json").stat().st_size > 2


@pytest.mark.parametrize("drop", ["/chain", "/tracers", "/arena"])
def test_bag_without_a_topic(cli_here, tmp_path, drop):
    copy_bag(REFERENCE / "glide", tmp_path / "bag", drop=drop)
    assert_one_line_error(cli_here("reprocess", tmp_path / "bag", "--out", tmp_path / "o"),
                          f"no {drop}")


@pytest.mark.parametrize("change, words", [
    ({"n_beads": 0}, "n_beads"), ({"tracer_diameter_m": -0.01}, "tracer_diameter_m"),
    ({"n_tracers": -3}, "n_tracers"), ({"arena_diameter_m": None}, "lacks"),
])
def test_bad_arena(cli_here, tmp_path, change, words):
    data = json.loads(next(d for t, d in _arena_of(REFERENCE / "glide")))
    data.update(change)
    data = {k: v for k, v in data.items() if v is not None}
    copy_bag(REFERENCE / "glide", tmp_path / "bag", arena_json=json.dumps(data))
    assert_one_line_error(cli_here("reprocess", tmp_path / "bag", "--out", tmp_path / "o"), words)


def _arena_of(path):
    from filament_lab_bags import cdr

    for topic, data in BagFrames(path).messages():
        if topic == "/arena":
            yield topic, cdr.deserialize(data, "std_msgs/msg/String").data


def test_truncated_bag_warns_once_and_succeeds(cli, tmp_path):
    proc = cli("toy", "--nt", "2000", "--sweeps", "150", "--out", tmp_path / "toy.csv",
               "--bag", tmp_path / "bag")
    assert proc.returncode == 0, proc.stderr
    src = tmp_path / "bag" / "bag.mcap"
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(src.read_bytes()[: src.stat().st_size // 2])
    proc = cli("reprocess", cut, "--out", tmp_path / "o", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("warning") == 1 and "truncated" in proc.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert 20 < summary["n_frames"] < 151 and "truncated" in summary["warnings"][0]


def test_bad_link_factor(cli_here, tmp_path):
    assert_one_line_error(cli_here("reprocess", REFERENCE / "glide", "--out", tmp_path / "o",
                        "--link-factor", "-1"), "link-factor")
    # A link of a million tracer diameters made every tracer one cluster, silently.
    assert_one_line_error(cli_here("reprocess", REFERENCE / "glide", "--out", tmp_path / "o",
                              "--link-factor", "1e6"),
                          "--link-factor must be a positive number at most 10 (tracer "
                          "diameters), got 1e+06")
    assert not (tmp_path / "o").exists()


def test_bad_master_curve(cli_here, tmp_path):
    binary = tmp_path / "curve.json"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00")
    for path, words in ((tmp_path / "none.json", "cannot be read"), (binary, "not JSON")):
        assert_one_line_error(cli_here("reprocess", REFERENCE / "glide", "--out", tmp_path / "o",
                                  "--master-curve", path), f"--master-curve {path}: {words}")
        assert not (tmp_path / "o").exists()


def test_master_curve_none_forecasts_from_the_series_alone(cli, tmp_path):
    proc = cli("reprocess", REFERENCE / "growth.mcap", "--out", tmp_path / "o", "--quiet",
               "--no-report", "--master-curve", "none")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["saturated"] and summary["forecast"]["source"] == "⟨s⟩(t)"
    assert summary["forecast"]["curve_s_L"] is None
    assert summary["s_L_forecast"] == summary["forecast"]["s_L"] > 0


def test_an_arena_that_does_not_describe_the_frames_is_warned_about(cli, tmp_path):
    """/arena declares 1 000 tracers and 3 beads in a 1 m arena; the frames hold 11 tracers,
    10 beads, one tracer 5 m out and one NaN (an outside read: reprocess said nothing)."""
    import numpy as np
    from filament_lab_bags.contract import Arena
    from filament_lab_bags.writer import BagWriter

    arena = Arena(system="robot", arena_diameter_m=1.0, tracer_diameter_m=0.02, n_tracers=1000,
                  bead_diameter_m=0.03, n_beads=3, contour_length_m=0.3)
    rng = np.random.default_rng(0)
    with BagWriter(tmp_path / "bag", arena=arena) as bag:
        for k in range(20):
            tracers = rng.uniform(-0.3, 0.3, (11, 2))
            tracers[0] = (5.0, 0.0) if k == 3 else tracers[0]
            tracers[1] = (np.nan, 0.0) if k == 4 else tracers[1]
            beads = np.column_stack([np.linspace(-0.15, 0.15, 10) + 0.01 * k, np.zeros(10)])
            bag.write_frame(k * 100_000_000, tracers_m=tracers, beads_m=beads)
    proc = cli("reprocess", tmp_path / "bag", "--out", tmp_path / "r", "--no-report")
    assert proc.returncode == 0, proc.stderr
    warnings = json.loads((tmp_path / "r" / "summary.json").read_text())["warnings"]
    assert "/arena declares n_tracers 1000, but the frames hold 11 to 11 tracers" in warnings
    assert "/arena declares n_beads 3, but /chain holds 10 poses a frame" in warnings
    assert any(w.startswith("positions lie up to 5 m from the arena's centre") for w in warnings)
    assert "1 positions are not finite numbers (left out)" in warnings, warnings
    proc = cli("reprocess", REFERENCE / "glide", "--out", tmp_path / "g", "--no-report")
    # The glide bag is 8 s: its centre of mass crosses the arena once, so t* is the ballistic
    # reading; and its ⟨s⟩(t) has not saturated. Those are its warnings.
    glide = json.loads((tmp_path / "g" / "summary.json").read_text())
    assert glide["t_star_reading"] == "ballistic"
    assert glide["warnings"][0] == (
        f"the centre of mass crossed the arena {glide['n_passages']} time(s), fewer than the two "
        "the paper's t* (one passage) needs: t* is D over its ballistic speed instead "
        "(t_star_reading)")
    assert glide["warnings"][1].startswith("s_L is null: ")
    # Nor is there a Smoluchowski fit (its window ends at half of an s_L not known) or a late
    # P(s) window (8 s is far from 50 t*): each is left out with its reason.
    assert glide["smoluchowski"] is None and glide["psd"]["late"] is None
    assert glide["left_out"]["Smoluchowski"].startswith("⟨s⟩(t) has not saturated")
    assert glide["left_out"]["P(s) late"].startswith("the run lasts ")
    # Every line on stderr says whose it is, and every warning printed is in summary.json.
    lines = proc.stderr.splitlines()
    prefix = "filament-lab reprocess: warning: "
    assert lines and all(line.startswith(prefix) for line in lines), lines
    assert [line.removeprefix(prefix) for line in lines] == glide["warnings"]


def test_an_arena_a_million_times_too_large_gives_no_W_and_says_so(cli, tmp_path):
    """/arena says 1e6 m; the frames stay within 5 cm (an outside read got W_m = 0.0 and
    t* = 3.5e9 s with no word). W cannot be resolved on a 4096-pixel raster of a 1e6 m arena,
    so it is null with its reason, and the misfit is a warning in summary.json."""
    import numpy as np
    from filament_lab_bags.contract import Arena
    from filament_lab_bags.writer import BagWriter

    arena = Arena(system="robot", arena_diameter_m=1e6, tracer_diameter_m=0.005, n_tracers=8,
                  bead_diameter_m=0.005, n_beads=5, contour_length_m=0.02)
    rng = np.random.default_rng(1)
    with BagWriter(tmp_path / "bag", arena=arena) as bag:
        for k in range(60):
            beads = np.column_stack([np.linspace(-0.01, 0.01, 5), np.zeros(5)])
            beads += 0.03 * np.array([np.cos(k / 5), np.sin(k / 5)])
            bag.write_frame(k * 100_000_000, tracers_m=rng.uniform(-0.05, 0.05, (8, 2)) / 1.5,
                            beads_m=beads)
    proc = cli("reprocess", tmp_path / "bag", "--out", tmp_path / "r", "--no-report")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["W_m"] is None and summary["W_over_D"] is None
    reason = summary["left_out"]["W"]
    assert reason.startswith("the arena is 2e+08 filament widths across")
    assert f"W is null: {reason}" in summary["warnings"]
    assert any(w.startswith("every position lies within 0.04") and "of its radius 5e+05 m: "
               "/arena does not fit the frames" in w for w in summary["warnings"]), summary[
                   "warnings"]
    assert all(f"warning: {w}" in proc.stderr for w in summary["warnings"])
