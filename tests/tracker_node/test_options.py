"""The tracking options `tracer_shape`, `wall_margin` and `blur_px`, each on frames drawn here
(not by tests/render_arena.py) so that the condition it exists for is present: square tracers
in compact rows, tracers packed against the wall (where the paper's filament leaves them), and
heavy sensor noise. Truth is the drawing."""

import re

import cv2
import numpy as np
import pytest
from filament_lab_analysis.clusters import Clusters
from filament_lab_tracker.arena import find_arena
from filament_lab_tracker.config import TrackConfig
from filament_lab_tracker.video import FrameTracker

SIZE, CENTRE, RADIUS, D_PX = 800, (400.0, 400.0), 360.0, 14.0
M_PER_PX = 0.6 / RADIUS
BASE = {"system": "robot", "arena_diameter_m": 1.2, "tracer_diameter_m": D_PX * M_PER_PX,
        "bead_diameter_m": 0.045, "n_beads": 4,
        "chain_hsv": [[95, 120, 80], [125, 255, 255]], "tracer_hsv": [[0, 0, 0], [179, 255, 90]]}


def _frame(tracers_px, *, square=False, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    img = np.full((SIZE, SIZE, 3), 215, np.uint8)
    cv2.circle(img, (400, 400), int(RADIUS + 9), (60, 60, 60), 18, lineType=cv2.LINE_AA)
    for x, y in tracers_px:
        _paint(img, x, y, square)
    for k in range(4):  # the filament, far from the tracers
        cv2.circle(img, (300 + 27 * k, 250), 13, (200, 90, 30), -1, lineType=cv2.LINE_AA)
    if noise:
        img = np.clip(img + rng.normal(0, noise, img.shape), 0, 255).astype(np.uint8)
    return img


def _paint(img, x, y, square, *, sub=8):
    """One tracer D_PX across at (x, y), by its exact coverage of each pixel (sub × sub
    samples): OpenCV's anti-aliased shapes cover 1.15× (discs) and 1.21× (squares) their
    nominal area, which would make every configured size look wrong."""
    x0, y0 = int(x - D_PX), int(y - D_PX)
    n = int(2 * D_PX) + 2
    s = (np.arange(n * sub) + 0.5) / sub
    gx, gy = np.meshgrid(x0 - 0.5 + s - x, y0 - 0.5 + s - y)
    inside = (np.maximum(np.abs(gx), np.abs(gy)) < D_PX / 2 if square
              else gx * gx + gy * gy < (D_PX / 2) ** 2)
    cover = inside.reshape(n, sub, n, sub).mean(axis=(1, 3))[..., None]
    box = img[y0 : y0 + n, x0 : x0 + n].astype(np.float64)
    img[y0 : y0 + n, x0 : x0 + n] = np.round(box * (1 - cover) + 35 * cover).astype(np.uint8)


def _rows(sizes, *, spacing=D_PX):
    """Straight rows of touching tracers, one per size, on a grid far from each other."""
    points = []
    for c, size in enumerate(sizes):
        anchor = np.array([130.0 + (c % 6) * 100, 330.0 + (c // 6) * 60])
        points += [anchor + [i * spacing, 0.0] for i in range(size)]
    return np.array(points)


def _tracker(frame, **options):
    config = TrackConfig.from_dict({**BASE, **options})
    return FrameTracker(config, find_arena(frame, config.arena_diameter_m), frame.shape[:2])


def _detect(frame, **options):
    return _tracker(frame, **options).detect(frame)[0]


def _sizes(points_px):
    return sorted(Clusters(D_PX).compute(points_px).sizes.tolist())


SIZES = [1, 1, 2, 3, 4, 5, 6, 2, 3, 1]


@pytest.mark.parametrize("square", [True, False], ids=["cubes", "discs"])
@pytest.mark.parametrize("shape", ["square", "disc"])
def test_the_footprint_is_measured_whatever_tracer_shape_says(square, shape):
    """Rows of up to six touching tracers, cubes or discs, with `tracer_shape` right or wrong:
    one tracer's area is measured from the frame, so every cluster size is exact. Counting with
    the configured area instead (the fault) miscounts every row when the shape is wrong. A
    wrong shape is named in one warning."""
    truth = _rows(SIZES)
    frame = _frame(truth, square=square)
    tracker = _tracker(frame, tracer_shape=shape)
    found = tracker.detect(frame)[0]
    assert _sizes(found) == sorted(SIZES)
    # k-means places the tracers of a row within 5 px (0.36 d) of their centres here.
    assert np.hypot(*(found[:, None] - truth[None]).transpose(2, 0, 1)).min(axis=0).max() < 6.0
    # One tracer's footprint is measured to 2 % of its drawn area; against the configured
    # tracer a wrong shape is named in one warning (beyond 15 %).
    drawn = D_PX**2 if square else np.pi * D_PX**2 / 4
    assert tracker.tracer_area_px == pytest.approx(drawn, rel=0.02)
    expected = D_PX**2 if shape == "square" else np.pi * D_PX**2 / 4
    ratio = {(True, "square"): 1.0, (True, "disc"): 4 / np.pi, (False, "square"): np.pi / 4,
             (False, "disc"): 1.0}[square, shape]
    assert tracker.tracer_area_px / expected == pytest.approx(ratio, abs=0.02)
    wrong = square != (shape == "square")
    assert (tracker.footprint_note is not None) == wrong
    if wrong:
        assert f"tracer_shape is {shape}" in tracker.footprint_note


def test_a_wrong_arena_diameter_is_named_and_counts_stay_right():
    """`arena_diameter_m: 2.4` for a 1.2 m arena halves every configured size in pixels, so
    each tracer would count as four. The measured footprint keeps the counts and the warning
    points at the diameters."""
    truth = _rows(SIZES)
    frame = _frame(truth)
    tracker = _tracker(frame, arena_diameter_m=2.4)
    assert _sizes(tracker.detect(frame)[0]) == sorted(SIZES)
    assert "check tracer_diameter_m and arena_diameter_m" in tracker.footprint_note
    # A 14 px disc measured, a 7 px disc expected.
    ratio = float(re.search(r"([\d.]+)× the", tracker.footprint_note)[1])
    assert ratio == pytest.approx(4.0, abs=0.1), tracker.footprint_note


def test_wall_margin_keeps_or_masks_tracers_against_the_wall():
    """Tracers packed against the wall (centres d/2 + 1 px inside it), where the paper's
    filament leaves them, and ten in the open. The margin must stay below a tracer radius over
    the arena radius (here 7/360 = 0.019) to keep them: the default 0.005 (1.8 px) keeps all;
    0.03 (10.8 px, the default until a test showed this) loses the wall's."""
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    r = RADIUS - D_PX / 2 - 1
    wall = np.column_stack([CENTRE[0] + r * np.cos(angles), CENTRE[1] + r * np.sin(angles)])
    open_ = _rows([1] * 10)
    frame = _frame(np.vstack([wall, open_]))
    kept = _detect(frame)
    assert len(kept) == 34
    assert np.hypot(*(kept[:, None] - wall[None]).transpose(2, 0, 1)).min(axis=0).max() < 1.5
    lost = _detect(frame, wall_margin=0.03)
    assert len(lost) < 34 - 20


@pytest.mark.parametrize("seed", [0, 1])
def test_blur_px_rescues_a_noisy_camera(seed):
    """Sensor noise of σ = 70 grey levels: without blur the speckle breaks tracers and adds
    false ones; `blur_px: 5` gives the exact cluster sizes back."""
    truth = _rows(SIZES)
    frame = _frame(truth, noise=70.0, seed=seed)
    assert _sizes(_detect(frame, blur_px=5)) == sorted(SIZES)
    assert _sizes(_detect(frame)) != sorted(SIZES)


@pytest.mark.parametrize(("change", "words"), [
    ({"n_beads": 10**9}, "n_beads must be an integer from 2 to 10000"),
    ({"tracer_diameter_m": 5.0}, "tracer_diameter_m = 5.0 is not smaller than half the arena"),
    ({"bead_diameter_m": 0.6}, "bead_diameter_m = 0.6 is not smaller than half"),
    ({"n_tracers": 10**12}, "n_tracers must be a whole number from 0 (not known) to"),
])
def test_sizes_that_cannot_be_are_refused(change, words):
    """A billion midline points (which hung `track`), tracers wider than the arena, more tracers
    than fit: refused when the configuration is read."""
    from filament_lab_tracker.config import TrackConfigError

    with pytest.raises(TrackConfigError) as err:
        TrackConfig.from_dict({**BASE, **change})
    assert words in str(err.value)
    assert TrackConfig.from_dict({**BASE, "n_beads": 10_000, "n_tracers": 1}).n_beads == 10_000
