"""Paths and the CLI runner shared by the tests (on pytest's pythonpath)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "bags" / "reference"
CLI = Path(sys.executable).with_name("filament-lab")


def run_cli(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``filament-lab`` as a user would; returns the finished process (text output)."""
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=600)


def run_cli_here(*args: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """``filament-lab``'s own ``main()`` in this process, for the bad-input cases: what
    :func:`run_cli` returns, without the second of interpreter start and imports per call.

    What the console script would do is kept: stdout and stderr captured, Python warnings
    off (run_cli's PYTHONWARNINGS=ignore), a ``SystemExit`` (argparse) as its status, and an
    exception ``main()`` lets through written as the interpreter writes it, a traceback and
    exit 1, so a test that forbids tracebacks still sees one.
    """
    import contextlib
    import io
    import traceback
    import warnings

    from filament_lab.cli import main

    out, err = io.StringIO(), io.StringIO()
    here = Path.cwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
                warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                code = main([str(a) for a in args])
            except SystemExit as exit_:
                if exit_.code is None or isinstance(exit_.code, int):
                    code = exit_.code or 0
                else:
                    print(exit_.code, file=sys.stderr)
                    code = 1
            except Exception:  # noqa: BLE001 - the interpreter's own last resort
                traceback.print_exc()
                code = 1
    finally:
        os.chdir(here)
    return subprocess.CompletedProcess(["filament-lab", *map(str, args)], code,
                                       out.getvalue(), err.getvalue())


def scipy_cluster_labels(xy: np.ndarray, link_distance: float) -> tuple[int, np.ndarray]:
    """Reference clustering, independent of filament_lab_analysis.clusters: scipy's cKDTree pairs
    closer than
    ``link_distance`` and connected components. Returns (number of clusters, labels)."""
    import numpy as np
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(xy)
    pairs = cKDTree(xy).query_pairs(link_distance, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)


def periodic_cluster_sizes(cells: np.ndarray, L: int) -> np.ndarray:
    """Reference clustering of occupied cells on an L × L torus, independent of
    filament_lab_sim.sweeping: scipy.ndimage.label (4-connectivity), then the labels touching across
    each pair of opposite edges merged. Returns the cluster sizes."""
    import numpy as np
    from scipy import ndimage
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    grid = np.zeros((L, L), bool)
    grid[cells[:, 0], cells[:, 1]] = True
    labels, n = ndimage.label(grid)
    edges = np.vstack([np.column_stack([labels[0], labels[-1]]),
                       np.column_stack([labels[:, 0], labels[:, -1]])])
    edges = edges[(edges > 0).all(axis=1)] - 1
    graph = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n))
    _, merged = connected_components(graph, directed=False)
    return np.bincount(merged, weights=np.bincount(labels[grid] - 1, minlength=n)).astype(int)


def copy_bag(src: Path, dst: Path, *, drop: str | None = None,
             arena_json: str | None = None) -> None:
    """Copy a bag message by message, leaving out topic ``drop`` or replacing /arena's JSON."""
    from filament_lab_bags import cdr
    from filament_lab_bags.contract import Arena
    from filament_lab_bags.reader import BagFrames
    from filament_lab_bags.writer import BagWriter

    unused = Arena(system="sim", arena_diameter_m=1, tracer_diameter_m=1, n_tracers=1,
                   bead_diameter_m=1, n_beads=1, contour_length_m=0)
    with BagWriter(dst, arena=unused) as bag:
        for topic, data in BagFrames(src).messages():
            if topic == drop:
                continue
            if topic == "/arena" and arena_json is not None:
                data = cdr.serialize_string(arena_json)
            bag.write_raw(topic, 0, data)


def assert_one_line_error(proc: subprocess.CompletedProcess, words: str = "") -> None:
    """Bad input: exit status 2, one line on stderr containing ``words``, no traceback."""
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr and words in lines[0], proc.stderr


#: The per-frame scalars analysis_node publishes, as timeseries.csv names them.
LIVE_SCALARS = ("mean_cluster_size", "n_clusters", "mean_radius_m")


def read_with_rosbags(bag: Path) -> tuple[dict, dict, dict]:
    """Message types, offered QoS and deserialised messages by topic, through rosbags' own
    Reader (independent of filament_lab_bags.reader; it needs the footer, index and
    metadata.yaml)."""
    from filament_lab_bags import cdr
    from rosbags.rosbag2 import Reader

    types, qos, messages = {}, {}, {}
    with Reader(bag) as reader:
        for c in reader.connections:
            types[c.topic] = c.msgtype
            qos[c.topic] = c.ext.offered_qos_profiles
        for connection, _, data in reader.messages():
            messages.setdefault(connection.topic, []).append(
                cdr.deserialize(data, connection.msgtype))
    return types, qos, messages


def reprocessed(bag: Path, out: Path) -> tuple[list[dict], dict]:
    """``filament-lab reprocess BAG --out OUT``: the rows of timeseries.csv and summary.json."""
    import csv
    import json

    proc = run_cli("reprocess", bag, "--out", out)
    assert proc.returncode == 0, proc.stderr
    with (out / "timeseries.csv").open() as f:
        rows = list(csv.DictReader(f))
    return rows, json.loads((out / "summary.json").read_text())


def assert_live_scalars_equal(messages: dict, rows: list[dict]) -> None:
    """The recorded /analysis/<scalar> Float64s equal the timeseries.csv columns, frame by
    frame (to the CSV's 9 significant digits; empty cells are NaN)."""
    import numpy as np

    for name in LIVE_SCALARS:
        live = [m.data for m in messages[f"/analysis/{name}"]]
        assert len(live) == len(rows), name
        np.testing.assert_allclose(live, [float(r[name] or "nan") for r in rows], rtol=1e-8,
                                   equal_nan=True)


def place(sim: Any, pos: np.ndarray) -> None:
    """Set a Simulation's positions from outside, with both neighbour lists rebuilt there."""
    sim.pos[:] = pos
    sim.ref_b[:] = pos
    sim.ref_t[:] = pos
    sim._build()


def engine_forces(sim: Any) -> np.ndarray:
    """The engine's deterministic forces on every particle of ``sim`` now (a copy)."""
    from filament_lab_sim import engine

    engine.compute_forces(sim.pos, sim.sig, sim.static, sim.static_sig, sim.lists, sim.bonds,
                          sim.params.k_bond, sim.triplets, sim.kappa, sim.psi0, sim.fp_share,
                          sim.force)
    return sim.force.copy()


def numeric_gradient(energy: Any, pos: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central-difference gradient of ``energy(positions)`` at ``pos``, shape of ``pos``."""
    import numpy as np

    grad = np.zeros_like(pos)
    for i in range(len(pos)):
        for a in range(pos.shape[1]):
            plus, minus = pos.copy(), pos.copy()
            plus[i, a] += h
            minus[i, a] -= h
            grad[i, a] = (energy(plus) - energy(minus)) / (2 * h)
    return grad


#: matplotlib's default colour cycle (tab10) as RGB, written out here rather than asked of the
#: library that drew the figure.
CYCLE_RGB = {"C0": (31, 119, 180), "C1": (255, 127, 14), "C2": (44, 160, 44),
             "C3": (214, 39, 40), "C4": (148, 103, 189)}


def assert_a_drawn_figure(path: Path, *, data: tuple[str, ...] = (),
                          spanning: float = 0.0) -> None:
    """Decoded by OpenCV (not the library that drew it): a figure of at least 400 × 300 px with
    axes and curves, not a blank canvas. Each colour in ``data`` (``"C0"``…``"C4"``) must be
    drawn, in at least 40 pixels within 40 levels of it, across at least ``spanning`` of the
    figure's width (a legend's sample spans about a twentieth)."""
    import cv2
    import numpy as np

    image = cv2.imread(str(path))
    assert image is not None, f"{path.name} does not decode"
    height, width = image.shape[:2]
    assert width >= 400 and height >= 300, (path.name, width, height)
    ink = (image.min(axis=2) < 200).mean()
    assert 0.002 < ink < 0.6, (path.name, ink)  # a "no tracers" panel has only its text
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20, path.name
    for name in data:
        bgr = np.array(CYCLE_RGB[name][::-1], dtype=int)
        _, xs = np.nonzero((np.abs(image.astype(int) - bgr) <= 40).all(axis=2))
        assert len(xs) >= 40, (path.name, name, "not drawn", len(xs))
        span = (xs.max() - xs.min()) / width
        assert span >= spanning, (path.name, name, f"spans {span:.2f} of the width")
