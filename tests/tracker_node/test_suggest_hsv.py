"""`track --suggest-hsv` on footage it was not developed on (tests/render_lit.py: one slanted
light, cubes with lit bevels and shadows, beads with highlights and shaded rims, a floor half
in shadow). An outside read found the proposed bounds tracking dark cubes on a light floor
exactly in 44 % of frames, where typed bounds gave 100 %: the suggested V upper bound cut the
cubes' lit faces. The proposed bounds must track as exactly as typed ones."""

import pytest
import yaml
from filament_lab_analysis.clusters import Clusters
from filament_lab_bags.reader import BagFrames
from render_lit import SCENES, render

N_FRAMES = 8
SEED = 0


def _exact(cli, tmp_path, truth, video, bounds, tag):
    """Fraction of frames whose tracer count and sorted cluster sizes are the truth's."""
    (tmp_path / f"{tag}.yaml").write_text(yaml.safe_dump({**truth.config, **bounds}))
    proc = cli("track", video, "--config", tmp_path / f"{tag}.yaml", "--out",
               tmp_path / f"{tag}-bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    frames = list(BagFrames(tmp_path / f"{tag}-bag"))
    assert len(frames) >= N_FRAMES - 2
    d = truth.config["tracer_diameter_m"]
    right = [sorted(Clusters(d).compute(f.tracers).sizes.tolist()) == truth.sizes
             for f in frames]
    return sum(right) / len(frames)


@pytest.mark.parametrize("name", list(SCENES))
def test_suggested_bounds_track_as_exactly_as_typed_ones(cli, tmp_path, name):
    video = tmp_path / "v.avi"
    truth = render(video, name, n_frames=N_FRAMES, seed=SEED)
    (tmp_path / "a.yaml").write_text(yaml.safe_dump({"arena_diameter_m":
                                                     truth.config["arena_diameter_m"]}))
    proc = cli("track", video, "--config", tmp_path / "a.yaml", "--suggest-hsv")
    assert proc.returncode == 0, proc.stderr
    suggested = yaml.safe_load(proc.stdout)
    typed = _exact(cli, tmp_path, truth, video, truth.typed, "typed")
    found = _exact(cli, tmp_path, truth, video, suggested, "suggested")
    print(f"{name}: exact frames, typed {typed:.0%}, suggested {found:.0%}; {suggested}")
    assert typed == 1.0  # the footage is trackable, and the typed bounds are right
    assert found >= typed, suggested


def test_write_config_gives_a_configuration_track_and_preview_take_as_it_is(cli, tmp_path):
    """From a file of one key, arena_diameter_m: `--suggest-hsv --write-config` writes every
    key track needs, the sizes measured on the first frame (the robot chain's six bots, the
    beads' diameter), and `--preview` and `track` take it unchanged, as exactly as typed."""
    video = tmp_path / "v.avi"
    truth = render(video, "light beads on a dark floor", n_frames=N_FRAMES, seed=SEED)
    (tmp_path / "a.yaml").write_text("arena_diameter_m: 1.2\n")
    out = tmp_path / "full.yaml"
    proc = cli("track", video, "--config", tmp_path / "a.yaml", "--suggest-hsv",
               "--write-config", out)
    assert proc.returncode == 0, proc.stderr
    text = out.read_text()
    assert "# system, tracer_diameter_m, bead_diameter_m, n_beads measured on the first " in text
    written = yaml.safe_load(text)
    assert written["system"] == "robot" and written["n_beads"] == 6
    assert written["tracer_diameter_m"] == pytest.approx(truth.config["tracer_diameter_m"],
                                                         rel=0.1)
    assert written["bead_diameter_m"] == pytest.approx(truth.config["bead_diameter_m"], rel=0.1)
    proc = cli("track", video, "--config", out, "--preview", tmp_path / "p.png")
    assert proc.returncode == 0 and f"{truth.n_tracers} tracers, a midline" in proc.stdout, proc
    proc = cli("track", video, "--config", out, "--out", tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
    d = truth.config["tracer_diameter_m"]
    frames = list(BagFrames(tmp_path / "bag"))
    assert all(sorted(Clusters(d).compute(f.tracers).sizes.tolist()) == truth.sizes
               for f in frames)
    # An existing file is kept without --force; --write-config alone is refused.
    again = cli("track", video, "--config", tmp_path / "a.yaml", "--suggest-hsv",
                "--write-config", out)
    assert again.returncode != 0 and "--force" in again.stderr
    alone = cli("track", video, "--config", tmp_path / "a.yaml", "--write-config", out)
    assert alone.returncode != 0 and "--write-config goes with --suggest-hsv" in alone.stderr


def test_write_config_on_a_worm_dish(cli, tmp_path):
    """One body, not bots: a worm, 16 midline points, its width from its area and outline."""
    from render_arena import render_worm

    truth = render_worm(tmp_path / "w.avi", n_frames=3)
    (tmp_path / "a.yaml").write_text(yaml.safe_dump(
        {"arena_diameter_m": truth.config["arena_diameter_m"]}))
    proc = cli("track", tmp_path / "w.avi", "--config", tmp_path / "a.yaml", "--suggest-hsv",
               "--write-config", tmp_path / "full.yaml")
    assert proc.returncode == 0, proc.stderr
    written = yaml.safe_load((tmp_path / "full.yaml").read_text())
    assert written["system"] == "worm" and written["n_beads"] == 16
    assert written["bead_diameter_m"] == pytest.approx(truth.config["bead_diameter_m"], rel=0.25)
    proc = cli("track", tmp_path / "w.avi", "--config", tmp_path / "full.yaml", "--out",
               tmp_path / "bag", "--quiet")
    assert proc.returncode == 0, proc.stderr
