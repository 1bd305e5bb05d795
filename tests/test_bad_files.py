"""Bad files and flags that once ended in a traceback or a silent surprise: one line, exit 2,
nothing written."""

from pathlib import Path

import pytest
from support import REFERENCE, ROOT, assert_one_line_error, run_cli_here

BAG = REFERENCE / "glide" / "glide.mcap"


@pytest.fixture
def cli():
    """``filament-lab`` in this process (about 150 calls here; the real console script's
    one-line errors are tested in test_cli.py)."""
    return run_cli_here


def _binary(tmp_path: Path) -> Path:
    path = tmp_path / "arena.mp4"
    path.write_bytes(BAG.read_bytes()[:3000])  # starts with MCAP's magic: not UTF-8
    return path


def test_a_binary_file_given_as_yaml(cli, tmp_path):
    binary = _binary(tmp_path)
    assert_one_line_error(cli("track", BAG, "--config", binary, "--out", tmp_path / "t"),
                          "not a text file (a configuration file is YAML)")
    assert_one_line_error(cli("sweep", binary), "not a text file (a sweep file is YAML)")
    assert not (tmp_path / "t").exists()


def test_a_text_file_as_checkpoint_is_refused_without_pickle(cli, tmp_path):
    (tmp_path / "c.npz").write_text("hello\n")
    proc = cli("sim", "--duration", "1", "--out", tmp_path / "b", "--resume", tmp_path / "c.npz")
    assert_one_line_error(proc, "not a filament-lab checkpoint (not an .npz archive)")
    assert "pickle" not in proc.stderr and not (tmp_path / "b").exists()



class _Planted:
    """Unpickled, it would write a file: what a hostile checkpoint could do."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        return (Path.write_text, (Path(self.path), "ran"))


def test_a_checkpoint_of_pickled_objects_is_refused_unloaded(tmp_path):
    """An .npz whose arrays are pickled objects (numpy writes them so by default): refused
    as such, and nothing in it runs."""
    import numpy as np
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_sim.run import Simulation

    planted = np.empty(1, dtype=object)
    planted[0] = _Planted(tmp_path / "ran.txt")
    np.savez(tmp_path / "c.npz", pos=planted, ref_b=planted, ref_t=planted, step=0, rng="{}",
             params="{}")
    with pytest.raises(FilamentLabError, match="holds pickled Python objects"):
        Simulation.resume(tmp_path / "c.npz")
    assert not (tmp_path / "ran.txt").exists()

def test_a_checkpoint_in_a_missing_folder_is_refused_before_the_run(cli, tmp_path):
    proc = cli("sim", "--duration", "2", "--out", tmp_path / "b", "--checkpoint",
               tmp_path / "nodir" / "c.npz")
    assert_one_line_error(proc, "the folder")
    assert not (tmp_path / "b").exists()


def test_an_existing_checkpoint_needs_force_unless_it_is_resumed(cli, tmp_path):
    c = tmp_path / "c.npz"
    assert cli("sim", "--duration", "0.5", "--out", tmp_path / "b1", "--checkpoint", c,
               "--quiet").returncode == 0
    before = c.read_bytes()
    assert_one_line_error(cli("sim", "--duration", "0.5", "--out", tmp_path / "b2",
                              "--checkpoint", c), "exists; pass --force")
    assert c.read_bytes() == before
    proc = cli("sim", "--duration", "0.5", "--out", tmp_path / "b3", "--resume", c,
               "--checkpoint", c, "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert c.read_bytes() != before  # continued in place
    after = c.read_bytes()
    for out in (tmp_path, c):  # --force with --out holding the resumed checkpoint: kept
        assert_one_line_error(cli("sim", "--duration", "0.5", "--out", out, "--resume", c,
                                  "--force"), "holds the input")
        assert c.read_bytes() == after


def test_resume_refuses_a_preset(cli, tmp_path):
    c = tmp_path / "c.npz"
    assert cli("sim", "--duration", "0.5", "--out", tmp_path / "b1", "--checkpoint", c,
               "--quiet").returncode == 0
    assert_one_line_error(cli("sim", "--duration", "1", "--out", tmp_path / "b2", "--resume", c,
                              "--preset", "paper"), "cannot change a resumed run")
    assert not (tmp_path / "b2").exists()


def test_a_bag_cut_before_its_arena_is_reported_as_truncated(cli, tmp_path):
    (tmp_path / "cut").mkdir()
    (tmp_path / "cut" / "cut.mcap").write_bytes(BAG.read_bytes()[:60])
    assert_one_line_error(cli("reprocess", tmp_path / "cut" / "cut.mcap", "--out",
                              tmp_path / "o"),
                          "truncated or damaged before /arena (it ends after 60 bytes)")


def _checkpoint(tmp_path: Path) -> Path:
    from filament_lab_sim.model import SimParams
    from filament_lab_sim.run import Simulation

    sim = Simulation(SimParams(n_beads=6, n_tracers=20, arena_diameter=20.0, seed=1))
    sim.run(50)
    sim.checkpoint(tmp_path / "c.npz")
    return tmp_path / "c.npz"


def test_a_cut_or_altered_checkpoint_is_one_line(cli, tmp_path):
    """A checkpoint cut short (a kill during a save by other tools), with a member missing, a
    position array of the wrong shape or type, or a broken random state: refused by name."""
    import numpy as np
    import pytest
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_sim.run import Simulation

    good = _checkpoint(tmp_path)
    with np.load(good) as data:
        members = {k: data[k] for k in data.files}
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[:2000])
    assert_one_line_error(cli("sim", "--duration", "1", "--out", tmp_path / "b", "--resume",
                              cut), "not a filament-lab checkpoint (unreadable, perhaps cut")
    assert not (tmp_path / "b").exists()
    cases = {"no pos": ({k: v for k, v in members.items() if k != "pos"}, r"\(no pos\)"),
             "pos shape": ({**members, "pos": members["pos"][:-1]}, "pos has shape"),
             "pos text": ({**members, "pos": np.array(["a"] * len(members["pos"]))},
                          "pos has shape"),
             "ref_t shape": ({**members, "ref_t": members["ref_t"].T}, "ref_t has shape"),
             "rng": ({**members, "rng": np.array('{"state": 1}')}, "random state"),
             "step": ({**members, "step": np.array("x")}, "step or random state"),
             "negative step": ({**members, "step": np.array(-5)}, "step -5 is negative"),
             "huge step": ({**members, "step": np.array(10**19, np.uint64)}, "past any run"),
             "nan pos": ({**members, "pos": np.full_like(members["pos"], np.nan)},
                         "pos holds a position that is not a finite number")}
    for name, (arrays, words) in cases.items():
        path = tmp_path / f"{name.replace(' ', '_')}.npz"
        np.savez(path, **arrays)
        with pytest.raises(FilamentLabError, match=words):
            Simulation.resume(path)
    assert Simulation.resume(good).step == 50


def test_a_checkpoint_save_that_dies_leaves_the_last_one_whole(tmp_path, monkeypatch):
    """The save goes to a temporary file and is renamed: a save stopped half-way (here numpy
    raising after writing some bytes) leaves the previous checkpoint as it was, and no
    temporary file behind."""
    import filament_lab_sim.run as run_module
    import pytest
    from filament_lab_sim.run import Simulation

    path = _checkpoint(tmp_path)
    before = path.read_bytes()
    sim = Simulation.resume(path)
    sim.run(10)

    def dies(out, **arrays):
        out.write(b"PK\x03\x04 half a zip")
        raise KeyboardInterrupt

    monkeypatch.setattr(run_module.np, "savez", dies)
    with pytest.raises(KeyboardInterrupt):
        sim.checkpoint(path)
    monkeypatch.undo()
    assert path.read_bytes() == before and Simulation.resume(path).step == 50
    sim.checkpoint(tmp_path / "plain")  # numpy's rule: the .npz suffix is added
    assert (tmp_path / "plain.npz").is_file() and Simulation.resume(tmp_path / "plain.npz")
    assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_what_a_second_outside_read_found(cli, tmp_path):
    """Each of these ended in a traceback, a MemoryError or a hang: a board pattern OpenCV
    cannot use or a mistyped size, a damaged summary given to figures, the sweeping model asked
    for an endless or enormous run, a tracking configuration in the wrong unit, a sweep of a
    billion replicas."""
    import json
    import shutil

    import yaml
    from render_arena import render

    png = tmp_path / "board.png"
    png.write_bytes(b"")
    for pattern in ("2x5", "100000x100000"):
        assert_one_line_error(cli("calibrate", png, "--pattern", pattern, "--square-m", "0.025",
                                  "--out", tmp_path / "c.yaml"),
                              "--pattern counts inner corners, from 3x3 to 1000x1000")
    assert_one_line_error(cli("calibrate", png, "--pattern", "9x6", "--square-m", "0",
                              "--out", tmp_path / "c.yaml"), "--square-m must be a positive")
    assert_one_line_error(cli("calibrate", png, "--pattern", "9x6", "--square-m", "inf",
                              "--out", tmp_path / "c.yaml"),
                          "argument --square-m: must be a finite number")
    report = tmp_path / "report"
    assert cli("reprocess", REFERENCE / "glide", "--out", report, "--no-report",
               "--quiet").returncode == 0
    good = json.loads((report / "summary.json").read_text())
    for change, words in (({"psd": {"start": {"counts": "x"}}}, "psd window 'start' is damaged"),
                          ({"psd": {"late": {"counts": [0, 3]}}}, "psd window 'late' is damaged"),
                          ({"psd": {"late": {"counts": [0, 3], "t_from_s": 0, "t_to_s": 1,
                                             "fit": {"gamma": "a"}}}}, "has a damaged fit"),
                          ({"n_tracers": 1e400}, "n_tracers is inf, not a whole number")):
        damaged = tmp_path / "damaged"
        shutil.rmtree(damaged, ignore_errors=True)
        damaged.mkdir()
        (damaged / "summary.json").write_text(json.dumps({**good, **change}))
        assert_one_line_error(cli("figures", damaged, "--out", tmp_path / "fig"), words)
        assert not (tmp_path / "fig").exists()
    for args, words in ((["--bag", tmp_path / "toy", "--sweep-s", "0"],
                         "--sweep-s must be a positive number"),
                        (["--bag", tmp_path / "toy", "--sweep-s", "inf"],
                         "argument --sweep-s: must be a finite number"),
                        (["--sweeps", "1e3", "--L", "2.5"], "argument --L: must be a whole"),
                        (["--sweeps", "1000000000000"], "n_sweeps must be at most 10,000,000"),
                        (["--L", "100000", "--nt", "5"], "L must be at most 4096"),
                        (["--bag", tmp_path / "toy", "--sweeps", "100000", "--record-every",
                          "1"], "record less often"),
                        (["--bag", tmp_path / "toy", "--sweeps", "2000000", "--sweep-s", "1000"],
                         "does not fit a bag's nanosecond stamps")):
        assert_one_line_error(cli("toy", "--out", tmp_path / "t.csv", *args), words)
        assert not (tmp_path / "toy").exists() and not (tmp_path / "t.csv").exists()
    config = render(tmp_path / "v.avi", n_frames=1).config
    for change, words in (({"gap_close": 1e6}, "gap_close must be a number at least 0 and at "
                                               "most 5"),
                          ({"arena_diameter_m": 1e300}, "arena_diameter_m must be a number at "
                                                        "least 1e-06 and at most 1000"),
                          ({"tracer_diameter_m": 1e-300}, "tracer_diameter_m must be"),
                          ({"fps": 1e9}, "fps must be a number at least 0 and at most 10000")):
        (tmp_path / "bad.yaml").write_text(yaml.safe_dump({**config, **change}))
        assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "bad.yaml",
                                  "--out", tmp_path / "bag"), words)
    sweep_csv = tmp_path / "sweeping"
    shutil.copytree(ROOT / "sweeps" / "sweeping", sweep_csv)
    table = (sweep_csv / "sweep.csv").read_text()
    for column, value, words in (("s_L", "inf", "s_L is inf, not a finite number"),
                                 ("W_over_D", "-1", "W_over_D is -1.0; no run has a negative "
                                                    "W_over_D")):
        rows = table.splitlines()
        header, cells = rows[0].split(","), rows[1].split(",")
        cells[header.index(column)] = value
        (sweep_csv / "sweep.csv").write_text("\n".join([rows[0], ",".join(cells), *rows[2:]])
                                             + "\n")
        assert_one_line_error(cli("figures", sweep_csv, "--out", tmp_path / "fig"), words)
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"model": "sweeping", "duration": 10**11,
                                                     "out": str(tmp_path / "o")}))
    assert_one_line_error(cli("sweep", tmp_path / "m.yaml", "--dry-run"),
                          "duration must be at most 10,000,000 sweeps")
    (tmp_path / "s.yaml").write_text(yaml.safe_dump({"duration": 1, "out": str(tmp_path / "o"),
                                                     "replicas": 10**9}))
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "replicas must be a whole number from 1 to 100000")
    (tmp_path / "s.yaml").write_text(yaml.safe_dump({"duration": 1, "out": str(tmp_path / "o"),
                                                     "replicas": 50_000,
                                                     "grid": {"kappa": [1.0, 2.0, 3.0]}}))
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "150,000 runs (grid × replicas); at most 100000")
    for config, words in (({"duration": 1e300}, "duration 1e+300 τ̃ is 1e+304 steps of dt = "
                                                "0.0001 τ̃; at most 1e+11"),
                          ({"duration": 10, "until_plateau": {"max_duration": 1e300}},
                           "until_plateau: max_duration 1e+300 τ̃ is"),
                          ({"duration": 1e308}, "duration 1e+308 τ̃ is over 1e308 steps"),
                          ({"duration": 10, "until_plateau": {"max_duration": 1e308}},
                           "until_plateau: max_duration 1e+308 τ̃ is over 1e308 steps"),
                          ({"duration": 1000, "grid": {"dt": [1e-4, 1e-9]}},
                           "duration 1000 τ̃ is 1e+12 steps of dt = 1e-09 τ̃")):
        (tmp_path / "s.yaml").write_text(yaml.safe_dump({"out": str(tmp_path / "o"), **config}))
        assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"), words)


def test_what_a_fourth_outside_read_found(cli, tmp_path):
    """A binary or odd metadata.yaml, a bare .npy as checkpoint, a folder as checkpoint, and
    calibration files no camera has: each one line (or, for the bag, read by its .mcap)."""
    import shutil

    import numpy as np
    import yaml
    from render_arena import render

    for k, metadata in enumerate((BAG.read_bytes()[:3000], b"rosbag2_bagfile_information:\n"
                                  b"  relative_file_paths: [5, [x]]\n")):
        bag = tmp_path / f"bag{k}"
        shutil.copytree(REFERENCE / "glide", bag)
        (bag / "metadata.yaml").write_bytes(metadata)
        proc = cli("reprocess", bag, "--out", tmp_path / f"r{k}")
        assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
        assert (tmp_path / f"r{k}" / "summary.json").is_file()
    np.save(tmp_path / "plain.npy", np.zeros(3))
    assert_one_line_error(cli("sim", "--duration", "1", "--out", tmp_path / "b", "--resume",
                              tmp_path / "plain.npy"),
                          "a single .npy array, not the .npz archive a checkpoint is")
    (tmp_path / "dir.npz").mkdir()
    assert_one_line_error(cli("sim", "--duration", "1", "--out", tmp_path / "b", "--force",
                              "--checkpoint", tmp_path / "dir.npz"), "dir.npz is a folder")
    assert not (tmp_path / "b").exists()
    truth = render(tmp_path / "v.avi", n_frames=2)
    good = {"camera_matrix": [[800.0, 0, 400], [0, 800, 400], [0, 0, 1]],
            "dist_coeffs": [0.0, 0, 0, 0, 0]}
    for change, words in (({"dist_coeffs": [0.1]}, "dist_coeffs must be 4, 5, 8, 12 or 14"),
                          ({"dist_coeffs": [0.1, 0, 0, float("nan")]}, "dist_coeffs must be"),
                          ({"camera_matrix": [[0.0] * 3] * 3}, "camera_matrix is not a camera's"),
                          ({"camera_matrix": [[float("nan")] * 3] * 3}, "camera_matrix is not"),
                          ({"floor_homography": [[1.0, 0, 0], [2, 0, 0], [0, 0, 1]]},
                           "floor_homography is not an invertible")):
        (tmp_path / "camera.yaml").write_text(yaml.safe_dump({**good, **change}))
        (tmp_path / "c.yaml").write_text(yaml.safe_dump({**truth.config,
                                                         "calibration": "camera.yaml"}))
        assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml",
                                  "--out", tmp_path / "t"), words)
        assert not (tmp_path / "t").exists()


def test_force_never_eats_an_input_and_a_fifth_read(cli, tmp_path):
    """`--force` with --out naming an input (or a folder holding one) is refused and the input
    stays; an /arena of impossible lengths, a sweep out with a NUL, and an existing
    arena-detection image are one line each."""
    import json
    import shutil

    import yaml
    from render_arena import render

    project = tmp_path / "proj"
    project.mkdir()
    truth = render(project / "v.avi", n_frames=2)
    (project / "robot.yaml").write_text(yaml.safe_dump(truth.config))
    before = (project / "v.avi").read_bytes()
    for out in (project / "v.avi", project / "robot.yaml", project):
        assert_one_line_error(cli("track", project / "v.avi", "--config", project / "robot.yaml",
                                  "--out", out, "--force"), "holds the input")
    assert (project / "v.avi").read_bytes() == before and (project / "robot.yaml").is_file()
    bag = tmp_path / "glide"
    shutil.copytree(REFERENCE / "glide", bag)
    for out in (bag, tmp_path):
        assert_one_line_error(cli("reprocess", bag, "--out", out, "--force"), "holds the input")
    assert (bag / "glide.mcap").is_file()
    assert_one_line_error(cli("reprocess", bag, "--out", tmp_path / "r", "--link-factor", "0"),
                          "--link-factor must be a positive number")
    assert_one_line_error(cli("reprocess", bag, "--out", tmp_path / "r", "--link-factor", "inf"),
                          "argument --link-factor: must be a finite number")
    from filament_lab_bags.contract import Arena
    from filament_lab_bags.errors import ContractError

    good = {"system": "sim", "arena_diameter_m": 0.05, "tracer_diameter_m": 0.0005,
            "bead_diameter_m": 0.001, "n_tracers": 10, "n_beads": 5, "contour_length_m": 0.004}
    Arena.from_dict(good)
    for change, words in (({"tracer_diameter_m": 1e308}, "lies outside 1e-12…1e12 m"),
                          ({"arena_diameter_m": 1e-300}, "lies outside"),
                          ({"bead_diameter_m": 0.03}, "is not smaller than half the arena")):
        try:
            Arena.from_dict({**good, **change})
        except ContractError as err:
            assert words in str(err), err
        else:
            raise AssertionError(change)
    (tmp_path / "s.yaml").write_text(json.dumps({"model": "sweeping", "duration": 5,
                                                 "out": str(tmp_path / "a\0b")}))
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "out must be a folder name")
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "s.yaml").write_text(json.dumps({"model": "sweeping", "duration": 5,
                                                 "out": str(tmp_path / "notes.txt")}))
    for force in ((), ("--force",)):
        assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run", *force),
                              "is a file, not a sweep folder")
    assert (tmp_path / "notes.txt").read_text() == "mine"
    png = tmp_path / "frame.png"
    import cv2
    import numpy as np
    cv2.imwrite(str(png), np.full((64, 64, 3), 200, np.uint8))  # no arena in it
    (tmp_path / "b.arena-detection.png").write_text("mine")
    assert_one_line_error(cli("track", png, "--config", project / "robot.yaml", "--out",
                              tmp_path / "b"), "(--force replaces it)")
    assert (tmp_path / "b.arena-detection.png").read_text() == "mine"


def test_what_a_sixth_outside_read_found(cli, tmp_path):
    """Calibration files with unknown or missing keys, or made at another resolution; an empty
    calibration name; summaries and sweep rows that are no run; values past any run's; a sweep
    out under ~; a run that cannot be laid out, named at --dry-run; a bag's metadata pointing
    outside it; a folder where a file is wanted; whole numbers as 8e2 in every file."""
    import json
    import shutil

    import yaml
    from render_arena import render

    truth = render(tmp_path / "v.avi", n_frames=2)  # 800 × 800 px
    good = {"camera_matrix": [[800.0, 0, 400], [0, 800, 400], [0, 0, 1]],
            "dist_coeffs": [0.0, 0, 0, 0, 0], "image_width": 800, "image_height": 800}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({**truth.config,
                                                     "calibration": "camera.yaml"}))
    for data, words in (
            ({**good, "camera_matrx": 1}, "unknown key 'camera_matrx'; did you mean "
                                          "'camera_matrix'?"),
            ({"camera_matrix": good["camera_matrix"]}, "not a calibration file: no dist_coeffs"),
            ({**good, "camera_matrix": "x"}, "camera_matrix is not a camera's"),
            ({**good, "camera_matrix": [[1, 2], [3]]}, "camera_matrix is not a camera's"),
            ({**good, "dist_coeffs": {"k1": 0}}, "dist_coeffs must be 4, 5, 8, 12 or 14"),
            ({**good, "image_width": 640, "image_height": 480},
             "made on 640×480 px images and the video is 800×800 px"),
            ({**good, "image_width": 0}, "image_width must be a whole number from 1"),
            ([1, 2], "a calibration file is a mapping")):
        (tmp_path / "camera.yaml").write_text(yaml.safe_dump(data))
        proc = cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml", "--out",
                   tmp_path / "t")
        assert_one_line_error(proc, words)
        assert not any(name in proc.stderr for name in ("KeyError", "ValueError", "TypeError"))
        assert not (tmp_path / "t").exists()
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({**truth.config, "calibration": " "}))
    assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml",
                              "--out", tmp_path / "t"),
                          "calibration must be a file name (leave the key out")
    # The figures count only runs.
    report = tmp_path / "report"
    assert cli("reprocess", REFERENCE / "glide", "--out", report, "--no-report",
               "--quiet").returncode == 0
    summary = json.loads((report / "summary.json").read_text())
    for data, words in (({}, "not a run's summary (n_frames is missing or 0)"),
                        ({**summary, "t_star": 1e308}, "t_star is 1e+308, past any run's")):
        (report / "summary.json").write_text(json.dumps(data))
        assert_one_line_error(cli("figures", report, "--out", tmp_path / "fig"), words)
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / "sweep.csv").write_text("name,s_L,n_frames\nrun_a,1.5,100\njunk\n")
    assert_one_line_error(cli("figures", sweep, "--out", tmp_path / "fig"),
                          "sweep.csv, line 3: not a row of the sweep table")
    assert not (tmp_path / "fig").exists()
    # Sweeps: ~ expands; every run is laid out at --dry-run, and a failing one is named.
    from filament_lab.sweep import expand, load_config

    (tmp_path / "s.yaml").write_text("model: sweeping\nduration: 1e3\nout: ~/runs/x\n"
                                     "grid:\n  n_tracers: [8e2, 50]\n")
    config = load_config(tmp_path / "s.yaml")
    assert config["out"] == str(Path.home() / "runs" / "x")
    assert [run["name"] for run in expand(config)] == ["n_tracers=800_seed=0",
                                                       "n_tracers=50_seed=0"]
    (tmp_path / "s.yaml").write_text(json.dumps({
        "duration": 1, "out": str(tmp_path / "o"), "grid": {"n_beads": [9, 45]},
        "set": {"topology": "split_tail", "topology_args": {"branch": 10}}}))
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "run n_beads=45_seed=0: the filament's initial layout reaches")
    # Whole numbers as 3e1 in a tracking configuration, as in a sweep file and --set.
    from filament_lab_tracker.config import TrackConfig

    config = TrackConfig.from_dict({**truth.config, "n_beads": 3e1}, source="c.yaml")
    assert config.n_beads == 30 and type(config.n_beads) is int
    # A bag whose metadata.yaml names a file outside it.
    bag = tmp_path / "glide"
    shutil.copytree(REFERENCE / "glide", bag)
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())
    meta["rosbag2_bagfile_information"]["relative_file_paths"] = ["../v.avi"]
    (bag / "metadata.yaml").write_text(yaml.safe_dump(meta))
    assert_one_line_error(cli("reprocess", bag, "--out", tmp_path / "r"),
                          "relative_file_paths names '../v.avi', not a file in the bag")
    # A folder where a file is wanted says so.
    for args, words in ((("sweep", tmp_path, "--dry-run"), "a folder, not a sweep file"),
                        (("track", tmp_path, "--config", tmp_path / "c.yaml", "--out",
                          tmp_path / "t"), "a folder, not a video file"),
                        (("track", tmp_path / "v.avi", "--config", tmp_path, "--out",
                          tmp_path / "t"), "a folder, not a configuration file"),
                        (("sim", "--duration", "1", "--resume", tmp_path, "--out",
                          tmp_path / "b"), "a folder, not a checkpoint")):
        assert_one_line_error(cli(*args), f"{tmp_path}: {words}")


def _board_png(path: Path, *, side_px: int = 40) -> Path:
    """A flat 10 × 7 checkerboard (9 × 6 inner corners) with a white margin."""
    import cv2
    import numpy as np

    squares = (np.indices((7, 10)).sum(axis=0) % 2).astype(np.uint8) * 255
    board = np.kron(squares, np.ones((side_px, side_px), np.uint8))
    cv2.imwrite(str(path), cv2.copyMakeBorder(board, 60, 60, 60, 60, cv2.BORDER_CONSTANT,
                                              value=255))
    return path


def test_what_a_seventh_outside_read_found(cli, tmp_path):
    """/arena counts and lengths no arena has; a damaged growth fit; --checkpoint without
    .npz; --force over a folder of other things, or a folder where a file goes; track's
    preview written before a refused output; toy bags reprocess would refuse; --set preset;
    1_0 and full-width digits; sim --out NAME.mcap; a negative toy seed; calibration views of
    two sizes, or one view four times, and a square no board has."""
    import json

    import cv2
    import yaml
    from filament_lab_bags.contract import Arena
    from filament_lab_bags.errors import ContractError
    from render_arena import render

    good = {"system": "sim", "arena_diameter_m": 0.05, "tracer_diameter_m": 0.0005,
            "bead_diameter_m": 0.001, "n_tracers": 10, "n_beads": 5, "contour_length_m": 0.004}
    for change, words in (({"contour_length_m": 1e308}, "contour_length_m = 1e+308 m lies "
                                                        "outside 1e-12…1e12 m"),
                          ({"n_beads": 10**30}, "n_beads = 1e+30 is past any arena's"),
                          ({"n_tracers": 10**30}, "n_tracers = 1e+30 is past any arena's")):
        try:
            Arena.from_dict({**good, **change})
        except ContractError as err:  # reprocess ended in a ValueError or TypeError
            assert words in str(err), err
        else:
            raise AssertionError(change)
    report = tmp_path / "report"
    assert cli("reprocess", REFERENCE / "glide", "--out", report, "--no-report",
               "--quiet").returncode == 0
    summary = json.loads((report / "summary.json").read_text())
    for change, words in (({"growth": 1}, "growth is damaged"),  # an AttributeError
                          ({"W_distribution_m": "x"}, "W_distribution_m is damaged"),
                          ({"n_tracers": float("nan")}, "n_tracers is nan, not a whole number"),
                          ({"n_tracers": 10**40}, "n_tracers is 10000000000000000000…, not a "
                                                  "whole number up to 2^53")):
        (report / "summary.json").write_text(json.dumps({**summary, **change}))
        assert_one_line_error(cli("figures", report, "--out", tmp_path / "fig"), words)
    # --checkpoint foo would write foo.npz, past the check of foo.
    (tmp_path / "foo.npz").write_bytes(b"mine")
    assert_one_line_error(cli("sim", "--duration", "0.5", "--out", tmp_path / "b", "--checkpoint",
                              tmp_path / "foo"), "name an .npz file")
    assert (tmp_path / "foo.npz").read_bytes() == b"mine"
    # --force replaces an earlier output of its kind, never a folder of other things.
    precious = tmp_path / "precious"
    precious.mkdir()
    (precious / "notes.txt").write_text("mine")
    png = _board_png(tmp_path / "board.png")
    for args, words in (
            (("calibrate", png, png, png, png, "--pattern", "9x6", "--square-m", "0.02",
              "--out", precious), "is a folder and the output is a file"),
            (("toy", "--sweeps", "5", "--out", precious), "is a folder and the output is a file"),
            (("sim", "--duration", "0.5", "--out", precious), "holds notes.txt, not a bag's"),
            (("reprocess", REFERENCE / "glide", "--out", precious),
             "holds notes.txt, not an earlier output (no summary.json)"),
            (("figures", report, "--out", precious), "not an earlier output (no figures.json)")):
        assert_one_line_error(cli(*args, "--force"), words)
        assert (precious / "notes.txt").read_text() == "mine"
    # Every output of track is checked before the first is written.
    truth = render(tmp_path / "v.avi", n_frames=2)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(truth.config))
    assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml",
                              "--preview", tmp_path / "ok.png", "--annotate",
                              tmp_path / "bad.txt", "--out", tmp_path / "t"),
                          "bad.txt: write a .mp4")
    assert not (tmp_path / "ok.png").exists()
    assert_one_line_error(cli("track", tmp_path / "v.avi", "--config", tmp_path / "c.yaml",
                              "--preview", tmp_path / "same.mp4", "--annotate",
                              tmp_path / "same.mp4", "--out", tmp_path / "t"),
                          "must name different files")
    # Small bad inputs, each once silent or a traceback.
    for args, words in (
            (("toy", "--sweeps", "5", "--out", tmp_path / "t.csv", "--bag", tmp_path / "tb",
              "--cell-m", "1e308"), "--cell-m must be from 1e-9 to 1e3 m"),
            (("toy", "--sweeps", "5", "--out", tmp_path / "t.csv", "--bag", tmp_path / "tb",
              "--sweep-s", "1e-300"), "--sweep-s at least 1e-6 s"),
            (("toy", "--sweeps", "5", "--seed", "-1", "--out", tmp_path / "t.csv"),
             "--seed must be in 0"),
            (("sim", "--duration", "1", "--set", "preset=robot", "--out", tmp_path / "b"),
             "--set preset would only relabel the run; use --preset"),
            (("sim", "--duration", "1", "--set", "seed=1_0", "--out", tmp_path / "b"),
             "--set seed must be a whole number"),
            (("sim", "--duration", "1", "--out", tmp_path / "b.mcap"), "a bag is a folder"),
            (("calibrate", png, "--pattern", "\uff19x6", "--square-m", "0.02", "--out",
              tmp_path / "c2.yaml"), "--pattern takes COLUMNSxROWS"),
            (("calibrate", png, "--pattern", "9x6", "--square-m", "1e-300", "--out",
              tmp_path / "c2.yaml"), "--square-m must be a positive length in metres, from "
                                     "1e-5 to 10"),  # cv2.error
            (("calibrate", png, png, png, png, "--pattern", "9x6", "--square-m", "0.02",
              "--out", tmp_path / "c2.yaml"), "fewer than 4 different views")):
        assert_one_line_error(cli(*args), words)
    for name in ("t.csv", "tb", "b", "b.mcap", "c2.yaml"):
        assert not (tmp_path / name).exists(), name
    (tmp_path / "s.yaml").write_text(json.dumps({"duration": 1, "out": str(tmp_path / "o"),
                                                 "set": {"preset": "robot"}}))
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "set: preset would only relabel the runs")
    small = tmp_path / "small.png"
    cv2.imwrite(str(small), cv2.resize(cv2.imread(str(png)), None, fx=0.5, fy=0.5))
    assert_one_line_error(cli("calibrate", png, small, "--pattern", "9x6", "--square-m", "0.02",
                              "--out", tmp_path / "c2.yaml"),
                          "calibrate one camera at one resolution")


def test_what_the_seventh_read_found_in_messages(cli, tmp_path):
    """Messages that named Python's internals or misled: a NUL in YAML (ReaderError), an
    output that holds the input (first told to pass --force, which was then refused),
    --checkpoint-every without --checkpoint (ignored), a compare too short to simulate; and
    reprocess's folder created with mkdtemp's 0700 instead of the umask's mode."""
    import os
    import shutil

    (tmp_path / "s.yaml").write_bytes(b"duration: 1\x00\nout: o\n")
    assert_one_line_error(cli("sweep", tmp_path / "s.yaml", "--dry-run"),
                          "not valid YAML (the control character U+0000 at character 11)")
    bag = tmp_path / "glide"
    shutil.copytree(REFERENCE / "glide", bag)
    assert_one_line_error(cli("reprocess", bag, "--out", bag), "holds the input")  # no --force
    assert_one_line_error(cli("sim", "--duration", "1", "--checkpoint-every", "100", "--out",
                              tmp_path / "b"), "--checkpoint-every goes with --checkpoint")
    assert_one_line_error(cli("compare", bag, "--out", tmp_path / "c", "--max-duration", "1e-300"),
                          "--max-duration must be at least 10 τ̃")
    assert cli("reprocess", bag, "--out", tmp_path / "r", "--no-report",
               "--quiet").returncode == 0
    umask = os.umask(0)
    os.umask(umask)
    assert (tmp_path / "r").stat().st_mode & 0o777 == 0o777 & ~umask
    # figures refuses a run given twice under two names: a bag and its own reprocess output,
    # a sweep and one of its runs' reports.
    assert_one_line_error(cli("figures", bag, tmp_path / "r", "--out", tmp_path / "f"),
                          "is the reprocess output of the bag")
    fig3 = ROOT / "sweeps" / "fig3"
    run = next(p for p in sorted(fig3.iterdir()) if (p / "report" / "summary.json").is_file())
    assert_one_line_error(cli("figures", fig3, run / "report", "--out", tmp_path / "f"),
                          f"is a run of the sweep {fig3}")
    assert not (tmp_path / "f").exists()


def test_what_an_eighth_outside_read_found(cli, tmp_path):
    """sweep --force emptied a folder of other things (the error itself said to pass --force);
    figures counted a report and its copy as two runs."""
    import shutil

    victim = tmp_path / "victim"
    (victim / "sub").mkdir(parents=True)
    (victim / "important.txt").write_text("data\n")
    (victim / "sub" / "x.csv").write_text("x\n")
    (tmp_path / "v.yaml").write_text(f"model: sweeping\nduration: 20\nout: {victim}\n"
                                     "grid:\n  w: [2]\n")
    for force in ((), ("--force",)):
        proc = cli("sweep", tmp_path / "v.yaml", "--quiet", *force)
        assert_one_line_error(proc, "not replaced even with --force")
        assert sorted(p.name for p in victim.rglob("*")) == ["important.txt", "sub", "x.csv"]
    report = tmp_path / "report"
    assert cli("reprocess", REFERENCE / "glide", "--out", report, "--no-report",
               "--quiet").returncode == 0
    shutil.copytree(report, tmp_path / "copy")
    proc = cli("figures", report, tmp_path / "copy", "--out", tmp_path / "fig")
    assert_one_line_error(proc, "are reports of the same bag")
    assert not (tmp_path / "fig").exists()
    # An empty path was the current folder, named '.': "--master-curve .: not a file".
    for args in (("reprocess", REFERENCE / "glide", "--out", tmp_path / "r", "--master-curve",
                  ""), ("sim", "--duration", "1", "--out", "")):
        assert_one_line_error(cli(*args), "must name a file or folder, not an empty text")
    assert "--preview" not in cli("calibrate", "--help").stdout  # options it does not have
    assert_one_line_error(cli("track", tmp_path / "frame_%03d.png", "--config", tmp_path / "v.yaml",
                              "--out", tmp_path / "t"), "an image sequence is not read")
    # --force replaced any file: a report's summary.json with the toy's CSV, a tracking
    # configuration with a calibration.
    before = (report / "summary.json").read_text()
    (tmp_path / "view.png").write_bytes(b"")
    for args in (("toy", "--sweeps", "5", "--out", report / "summary.json"),
                 ("calibrate", tmp_path / "view.png", "--pattern", "9x6", "--square-m", "0.025",
                  "--out", report / "summary.json")):
        assert_one_line_error(cli(*args, "--force"), "is not an earlier output of this command")
    assert (report / "summary.json").read_text() == before
    assert cli("toy", "--sweeps", "5", "--out", tmp_path / "t.csv").returncode == 0
    assert cli("toy", "--sweeps", "5", "--out", tmp_path / "t.csv", "--force").returncode == 0


def test_a_checkpoint_whose_parameters_are_not_a_mapping_is_refused_in_words(tmp_path):
    import numpy as np
    from filament_lab_bags.errors import FilamentLabError
    from filament_lab_sim.presets import preset
    from filament_lab_sim.run import Simulation

    c = tmp_path / "c.npz"
    Simulation(preset("worm")).checkpoint(c)
    with np.load(c) as data:
        arrays = dict(data)
    np.savez(c, **{**arrays, "params": np.array("[1, 2]")})
    with pytest.raises(FilamentLabError, match=r"\(its parameters are a list, not a mapping\)$"):
        Simulation.resume(c)


def test_an_output_in_a_folder_that_cannot_be_written_is_refused_first(tmp_path, capsys,
                                                                        monkeypatch):
    """toy with its bag in a read-only folder wrote its CSV, then failed on the bag (and the
    CSV blocked a rerun); sim failed on the checkpoint after recording, naming numpy's
    temporary file. Now both say so before writing anything. (As root, a folder's mode does
    not stop a write, so the read-only folder is os.access's answer here.)"""
    import os

    from filament_lab.cli import main

    locked = tmp_path / "ro"
    locked.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **kw: Path(p) != locked
                        and real(p, mode, **kw))
    for argv in (["toy", "--sweeps", "5", "--out", str(tmp_path / "t.csv"), "--bag",
                  str(locked / "bag")],
                 ["sim", "--duration", "1", "--out", str(tmp_path / "b"), "--checkpoint",
                  str(locked / "c.npz")]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and f"cannot write in {locked} (a read-only disk" in err[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ro"]
