"""Bad input from a generated corpus (hypothesis), not hand-picked cases: YAML files for
`track --config` and `sweep`, `--set` values for `sim` (and sim_node, which reads the same
parameters), node parameter values, and bag bytes cut and corrupted. The property is the
project's rule for bad input: a clear error of the project's own type (one line from the CLI,
exit status 2), never another exception (a traceback). Each example runs in-process.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest
import yaml
from filament_lab_bags.errors import FilamentLabError
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from support import REFERENCE

FAST = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])

scalars = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12),
    st.just("1e400"), st.just("nan"), st.just(""), st.just("-0"))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)),
    max_leaves=8)

TRACK_KEYS = ["system", "arena_diameter_m", "tracer_diameter_m", "bead_diameter_m", "n_beads",
              "chain_hsv", "tracer_hsv", "tracer_shape", "wall_margin", "gap_close", "blur_px",
              "calibration", "fps", "contour_length_m", "wal_margin", "n_tracers"]
GOOD_TRACK = {"system": "robot", "arena_diameter_m": 1.2, "tracer_diameter_m": 0.02,
              "bead_diameter_m": 0.045, "n_beads": 8,
              "chain_hsv": [[95, 120, 80], [125, 255, 255]],
              "tracer_hsv": [[0, 0, 0], [179, 255, 90]]}


def _yaml_text(data: object) -> str:
    try:
        return yaml.safe_dump(data, allow_unicode=True)
    except yaml.YAMLError:
        return "{"


@FAST
@given(changes=st.dictionaries(st.sampled_from(TRACK_KEYS), values, min_size=1, max_size=4),
       drop=st.lists(st.sampled_from(list(GOOD_TRACK)), max_size=2))
def test_tracking_configs(tmp_path_factory, changes, drop):
    from filament_lab_tracker.config import load_config

    config = {k: v for k, v in {**GOOD_TRACK, **changes}.items() if k not in drop}
    path = tmp_path_factory.mktemp("cfg") / "c.yaml"
    path.write_text(_yaml_text(config))
    try:
        loaded = load_config(path)
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()
        return
    assert loaded.arena_diameter_m > 0 and loaded.n_beads >= 1


def test_a_tracking_config_in_e_notation_is_read_as_numbers(tmp_path):
    """``tracer_diameter_m: 2e-2`` is 2 cm (YAML 1.2), not the text that PyYAML would make of
    it and the range check would then refuse."""
    from filament_lab_tracker.config import load_config

    rest = {k: v for k, v in GOOD_TRACK.items() if k != "tracer_diameter_m"}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(rest) + "tracer_diameter_m: 2e-2\n")
    assert load_config(path).tracer_diameter_m == 0.02


@pytest.fixture(scope="module")
def small_video(tmp_path_factory) -> Path:
    from render_arena import render

    path = tmp_path_factory.mktemp("video") / "arena.avi"
    render(path, n_frames=3, size=(320, 320))
    return path


sizes = st.one_of(values, st.integers(-3, 10**12), st.sampled_from([2, 10_000, 10_001]),
                  st.floats(1e-9, 1e9))


@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(changes=st.dictionaries(st.sampled_from(TRACK_KEYS), sizes, min_size=1, max_size=3))
def test_a_config_that_loads_tracks_or_says_why(small_video, tmp_path_factory, changes):
    """What ``load_config`` accepts, ``track`` runs on a short video: to the end, or with one
    line of the project's own error (a billion midline points once loaded and then hung)."""
    from filament_lab_tracker.config import load_config
    from filament_lab_tracker.video import track

    where = tmp_path_factory.mktemp("track")
    (where / "c.yaml").write_text(_yaml_text({**GOOD_TRACK, **changes}))
    try:
        config = load_config(where / "c.yaml")
        track(small_video, config, where / "bag", progress=False)
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()


@FAST
@given(text=st.one_of(st.text(max_size=200), st.binary(max_size=200).map(
    lambda b: b.decode("latin-1"))))
def test_any_text_as_a_tracking_config(tmp_path_factory, text):
    from filament_lab_tracker.config import load_config

    path = tmp_path_factory.mktemp("cfg") / "c.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogateescape")
    with pytest.raises(FilamentLabError):
        load_config(path)


SWEEP_KEYS = ["preset", "duration", "out", "replicas", "report", "set", "grid", "extra"]


@FAST
@given(config=st.dictionaries(st.sampled_from(SWEEP_KEYS), values, max_size=6),
       grid=st.dictionaries(st.sampled_from(["kappa", "n_beads", "n_tracers", "f_p", "seed",
                                             "nope"]),
                            st.lists(scalars, min_size=1, max_size=3), max_size=2))
def test_sweep_files_are_checked_before_anything_runs(tmp_path_factory, config, grid):
    """load_config + expand either accept a file whose every run is valid, or refuse it with a
    SweepConfigError: nothing is left to fail on the workers."""
    from filament_lab.sweep import expand, load_config
    from filament_lab_sim.model import SimParams

    folder = tmp_path_factory.mktemp("sweep")
    data = {"duration": 1, "out": str(folder / "out"), **config}
    if grid:
        data["grid"] = grid
    path = folder / "s.yaml"
    path.write_text(_yaml_text(data))
    try:
        runs = expand(load_config(path))
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()
        return
    from filament_lab_sim.presets import preset
    base = preset(load_config(path)["preset"])
    from filament_lab_sim.run import build_topology

    for run in runs:  # what a worker would do first: every run validates and builds
        params = base.with_updates(run["overrides"])
        assert isinstance(params, SimParams)
        build_topology(params.validate())
    assert not (folder / "out").exists()


SIM_KEYS = ["n_beads", "n_tracers", "kappa", "f_p", "arena_diameter", "n_reinjectors", "seed",
            "record_every", "length_unit_m", "time_unit_s", "dt", "tracer_diameter",
            "tracer_gamma", "k_bond", "kT", "skin", "topology", "topology_args", "kapa"]
set_values = st.one_of(
    st.text(max_size=10), st.integers(-10**6, 10**9).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["1e400", "nan", "-inf", "0", "-1", "2.5", "true", "[]", "{}",
                     '{"branch": -3}', "starfish", "linear", "1_000"]))


topology_args = st.dictionaries(
    st.sampled_from(["arms", "arm_beads", "branch", "head_f_p", "kappa_head", "x"]),
    st.one_of(st.integers(-5, 10**12), st.floats(allow_nan=True), st.text(max_size=4),
              st.booleans()), max_size=3).map(lambda d: json.dumps(d))
set_values = st.one_of(set_values, topology_args)


@FAST
@given(items=st.lists(st.tuples(st.sampled_from(SIM_KEYS), set_values), min_size=1,
                      max_size=3),
       topology=st.sampled_from(["linear", "split_tail", "starfish", "snake", "scoop"]))
def test_sim_set_values(items, topology):
    """`sim --set K=V` (and sim_node's parameters, parsed the same way): a bad value is a
    FilamentLabError before the simulation is built; a good set of values validates."""
    from filament_lab_sim.model import parse_set
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import build_topology

    base = preset("paper").with_updates({"topology": topology})
    try:
        params = base.with_updates(parse_set([f"{k}={v}" for k, v in items], base)).validate()
        build_topology(params)
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()
        return
    assert params.n_beads >= 1 and params.dt > 0 and math.isfinite(params.kappa)


@FAST
@given(value=st.one_of(scalars, st.lists(scalars, max_size=3)))
def test_node_parameter_validators(value):
    """The check every node parameter goes through (filament_lab_bags.params.Param): a number
    within range
    of the row's type, or ValueError with the parameter's name (one refusal)."""
    from filament_lab_bags.params import Param

    rows = (Param(name="count", default=0, minimum=0, description="."),
            Param(name="rate", default=1.0, positive=True, description="."),
            Param(name="port", default=1, minimum=0, maximum=65535, description="."))
    for row in rows:
        try:
            result = row.check(value)
        except ValueError as err:
            assert str(err).startswith(f"parameter {row.name} ")
            continue
        assert math.isfinite(result) and not isinstance(result, bool)
        assert type(result) is type(row.default)


@pytest.fixture(scope="module")
def checkpoint_bytes(tmp_path_factory):
    from filament_lab_sim.model import SimParams
    from filament_lab_sim.run import Simulation

    sim = Simulation(SimParams(n_beads=5, n_tracers=8, arena_diameter=20.0, seed=2))
    sim.run(20)
    path = tmp_path_factory.mktemp("ck") / "c.npz"
    sim.checkpoint(path)
    return path.read_bytes()


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(cut=st.floats(0, 1), flips=st.lists(st.tuples(st.floats(0, 1), st.integers(0, 255)),
                                           max_size=6))
def test_corrupted_checkpoints_are_one_error(tmp_path_factory, checkpoint_bytes, cut, flips):
    """A checkpoint cut at any length or with bytes overwritten anywhere: resumed (the change
    hit nothing that matters), or refused with the project's error, never another exception."""
    from filament_lab_sim.run import Simulation

    data = bytearray(checkpoint_bytes[: max(1, int(cut * len(checkpoint_bytes)))])
    for where, byte in flips:
        data[min(int(where * len(data)), len(data) - 1)] = byte
    path = tmp_path_factory.mktemp("ck") / "c.npz"
    path.write_bytes(bytes(data))
    try:
        Simulation.resume(path)
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()


@pytest.fixture(scope="module")
def glide_bytes():
    bag = REFERENCE / "glide"
    return {p.name: p.read_bytes() for p in bag.iterdir()}


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(cut=st.floats(0, 1), flips=st.lists(st.tuples(st.floats(0, 1), st.integers(0, 255)),
                                           max_size=6),
       yaml_text=st.one_of(st.none(), st.text(max_size=80)))
def test_corrupted_bags_are_one_error(tmp_path_factory, glide_bytes, cut, flips, yaml_text):
    """The reference bag cut at any length, bytes overwritten anywhere, metadata.yaml replaced
    by any text: reprocess finishes, or stops with a BagError/ContractError (FilamentLabError)."""
    from filament_lab_analysis.reprocess import reprocess

    folder = tmp_path_factory.mktemp("bag")
    bag = folder / "glide"
    bag.mkdir()
    for name, data in glide_bytes.items():
        if name.endswith(".mcap"):
            data = bytearray(data[: max(1, int(cut * len(data)))])
            for where, byte in flips:
                data[min(int(where * len(data)), len(data) - 1)] = byte
            data = bytes(data)
        elif yaml_text is not None:
            data = yaml_text.encode("utf-8", "surrogateescape")
        (bag / name).write_bytes(data)
    try:
        reprocess(bag, folder / "out", progress=False, report=False)
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def test_the_cli_turns_these_errors_into_one_line(tmp_path, capsys):
    """The same errors through the CLI: exit 2 and one stderr line (the dispatcher's)."""
    from filament_lab.cli import main

    (tmp_path / "c.yaml").write_text("n_beads: [1, 2]\n")
    assert main(["track", str(REFERENCE / "make_reference.py"), "--config",
                 str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o")]) == 2
    assert main(["sim", "--set", "kappa=nan", "--duration", "1", "--out",
                 str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("filament-lab ") for line in err), err
    assert not Path(tmp_path / "s").exists()


@FAST
@given(L=st.integers(-3, 40), n_tracers=st.integers(-3, 1700), w=st.integers(-2, 25),
       n_sweeps=st.integers(-2, 60), record_every=st.integers(-2, 70))
def test_sweeping_model_parameters(L, n_tracers, w, n_sweeps, record_every):
    """`filament-lab toy`'s parameters: refused with a ValueError (one line from the CLI), or a
    run that conserves its tracers on the grid and halts only with an empty site left nowhere."""
    from filament_lab_sim.sweeping import run_sweeping

    try:
        res = run_sweeping(L=L, n_tracers=n_tracers, w=w, n_sweeps=n_sweeps,
                           record_every=record_every)
    except ValueError as err:
        assert "\n" not in str(err)
        return
    assert res.n_clusters.shape == (len(res.bands) + 1,) and (res.n_clusters >= 1).all()
    for cells in res.positions:
        assert len({tuple(c) for c in cells}) == n_tracers
        assert ((cells >= 0) & (cells < L)).all()


@pytest.fixture(scope="module")
def glide_summary(tmp_path_factory):
    from filament_lab_analysis.reprocess import reprocess

    out = tmp_path_factory.mktemp("glide") / "report"
    reprocess(REFERENCE / "glide", out, progress=False, report=False)
    return json.loads((out / "summary.json").read_text())


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(changes=st.dictionaries(st.sampled_from(
    ["n_tracers", "n_frames", "s_L", "lp_over_lc", "W_over_D", "t_star", "growth", "psd",
     "W_distribution_m", "arena_diameter_m", "saturated", "system", "n_beads", "bag"]),
    values, min_size=1, max_size=4))
def test_damaged_summaries_given_to_figures(tmp_path_factory, glide_summary, changes):
    """`figures` on a reprocess output whose summary.json is damaged anywhere: figures drawn, or
    one error of the project's own type."""
    from filament_lab.figures import figures

    folder = tmp_path_factory.mktemp("fig")
    (folder / "report").mkdir()
    (folder / "report" / "summary.json").write_text(json.dumps({**glide_summary, **changes}))
    try:
        figures([folder / "report"], folder / "out")
    except FilamentLabError as err:
        assert "\n" not in str(err).strip()
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@FAST
@given(option=st.sampled_from(["calibrate --pattern", "calibrate --square-m", "calibrate --every",
                               "compare --max-duration", "compare --seed", "figures --run",
                               "reprocess --link-factor"]),
       value=st.one_of(st.text(max_size=12), st.just("1e400"), st.just("-0"), st.just("nan"),
                       st.floats(allow_nan=True).map(repr), st.integers().map(str)))
def test_option_values_of_every_command(tmp_path_factory, capsys, option, value):
    """Any text as the value of an option of calibrate, compare, figures and reprocess, on
    inputs that do not exist (the commands' work is too slow to draw; a good value meets the
    missing input): exit 2 and one stderr line, never a traceback."""
    from filament_lab.cli import main

    folder = tmp_path_factory.mktemp("opt")
    command, flag = option.split()
    required = {"calibrate": [str(folder / "view.png"), "--pattern", "9x6", "--square-m",
                              "0.025", "--out", str(folder / "c.yaml")],
                "compare": [str(folder / "bag"), "--out", str(folder / "o")],
                "figures": [str(folder / "in"), "--out", str(folder / "o")],
                "reprocess": [str(folder / "bag"), "--out", str(folder / "o")]}[command]
    try:
        code = main([command, *required, f"{flag}={value}"])
    except SystemExit as exit_:  # argparse
        code = exit_.code
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("filament-lab "), (code, err)
    assert not (folder / "o").exists() and not (folder / "c.yaml").exists()
