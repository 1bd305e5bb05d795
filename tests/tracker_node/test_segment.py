"""Counting helpers of filament_lab_tracker.segment, against hand cases and brute force."""

import itertools

import numpy as np
import pytest
from filament_lab_tracker.segment import constrained_counts


def test_rounding_to_a_total_by_hand():
    """Estimates 1.0, 2.45, 3.55, 1.1 round to 1, 2, 4, 1 (8). One more tracer goes to the
    2.45 blob (cost (2(n − x) + 1)/x = 0.04, the cheapest); one fewer comes off the 3.55 blob
    (0.03). A total the estimates cannot reach within 0.9 of each keeps its shortfall."""
    x = [1.0, 2.45, 3.55, 1.1]
    assert constrained_counts(x, 8).tolist() == [1, 2, 4, 1]
    assert constrained_counts(x, 9).tolist() == [1, 3, 4, 1]
    assert constrained_counts(x, 7).tolist() == [1, 2, 3, 1]
    assert constrained_counts(x, 20).sum() < 20
    assert constrained_counts(x, 20).tolist() == [1, 3, 4, 2]  # 1.1 → 2 is the last within 0.9
    assert constrained_counts(x, 1).tolist() == [1, 2, 3, 1]  # and never below one a blob


@pytest.mark.parametrize("seed", range(30))
def test_the_rounding_is_the_most_likely_one(seed):
    """Against brute force over every count vector within 0.9 of the estimates: the greedy steps
    reach the least Σ (n − x)²/x among those that sum to the total (when one does)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.6, 6.0, rng.integers(2, 6))
    total = int(round(x.sum())) + int(rng.integers(-2, 3))
    choices = [[n for n in range(1, 9) if abs(n - xi) <= 0.9] for xi in x]
    best = None
    for combo in itertools.product(*choices):
        if sum(combo) == total:
            cost = sum((n - xi) ** 2 / xi for n, xi in zip(combo, x))
            best = cost if best is None or cost < best else best
    got = constrained_counts(x, total)
    if best is None:
        assert got.sum() != total
    else:
        assert got.sum() == total
        assert sum((n - xi) ** 2 / xi for n, xi in zip(got, x)) == pytest.approx(best)


def test_coverage_by_hand_clips_each_pixel_to_zero_and_one():
    """A 3 × 4 blob on a floor of 200 grey, tracer colour 50: ten pixels at 50 cover 1 each, two
    darker than the tracer (0) are clipped to 1 (unclipped 1.33 each), the ring around the
    blob at floor grey covers 0, and one ring pixel brighter than the floor (255) is clipped
    to 0 (unclipped −0.37). One tracer's worth more or less turns on each clip."""
    import cv2
    from filament_lab_tracker.segment import blob_coverage

    frame = np.full((20, 20, 3), 200, np.uint8)
    frame[8:12, 8:11] = 50
    frame[8, 8] = frame[11, 10] = 0
    frame[7, 9] = 255  # a glint just above the blob
    mask = np.zeros((20, 20), np.uint8)
    mask[8:12, 8:11] = 1
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    clear = (labels == 0).astype(np.uint8)
    clear[7, 9] = 0  # the glint is not floor
    chain = np.zeros((20, 20), np.uint8)
    cover = blob_coverage(frame, labels, stats, np.array([1]), chain, clear,
                          np.array([200.0, 200, 200]), np.array([50.0, 50, 50]))
    assert cover.tolist() == [pytest.approx(12.0, abs=1e-12)]


def _one_blob_frame(floor=200, core=50):
    """A 30 × 30 floor with one 3 × 3 blob at rows and columns 10–12 of the tracer colour."""
    import cv2

    frame = np.full((30, 30, 3), floor, np.uint8)
    frame[10:13, 10:13] = core
    mask = np.zeros((30, 30), np.uint8)
    mask[10:13, 10:13] = 1
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    return frame, mask, labels, stats


def _cover(frame, labels, stats, *, chain=None, clear=None, floor=200.0, core=50.0, ks=(1,)):
    from filament_lab_tracker.segment import blob_coverage

    chain = np.zeros(labels.shape, np.uint8) if chain is None else chain
    clear = (labels == 0).astype(np.uint8) if clear is None else clear
    return blob_coverage(frame, labels, stats, np.array(ks), chain, clear,
                         np.full(3, floor), np.full(3, core)).tolist()


def test_coverage_reads_the_ring_around_a_blob_as_partial_tracer():
    """Nine pixels of tracer colour (1 each), and the ring within 2 px that is half-way to
    the floor (0.5 each): the anti-aliased rim of a real tracer counts by how much it covers."""
    frame, _, labels, stats = _one_blob_frame()
    ring = np.zeros((30, 30), bool)
    ring[8:15, 8:15] = True
    ring[10:13, 10:13] = False
    frame[ring] = 125  # half-way between 200 and 50
    clear = np.ones((30, 30), np.uint8)
    clear[6:17, 6:17] = 0  # the box's own floor is not clear: the frame's floor is used
    assert _cover(frame, labels, stats, clear=clear) == [pytest.approx(9 + 0.5 * 40)]


def test_coverage_leaves_out_the_filament_and_other_blobs_pixels():
    """The same half-way ring of 40 pixels, its left column (7) on the filament's mask, and
    another blob one row below it: the ring's bottom row touches that blob at columns 9–13
    (5 more left out); a ring pixel two rows from it still counts."""
    import cv2

    frame, mask, _, _ = _one_blob_frame()
    frame[8:15, 8:15] = np.where(mask[8:15, 8:15, None] > 0, 50, 125)
    chain = np.zeros((30, 30), np.uint8)
    chain[8:15, 8] = 1
    clear = np.zeros((30, 30), np.uint8)
    assert _cover(frame, labels := cv2.connectedComponentsWithStats(mask, connectivity=8)[1],
                  cv2.connectedComponentsWithStats(mask, connectivity=8)[2], chain=chain,
                  clear=clear) == [pytest.approx(9 + 0.5 * (40 - 7))]
    assert labels.max() == 1
    mask[15, 10:13] = 1
    frame[15, 10:13] = 50
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    assert labels.max() == 2
    got = _cover(frame, labels, stats, chain=chain, clear=clear, ks=(1, 2))
    assert got[0] == pytest.approx(9 + 0.5 * (40 - 7 - 5))


def test_coverage_is_nan_without_contrast_and_uses_the_local_floor():
    frame, _, labels, stats = _one_blob_frame(floor=200, core=195)
    assert np.isnan(_cover(frame, labels, stats, core=195.0)[0])
    # A local floor of 180 (the clear pixels of the box), not the frame's 200: the blob of 50
    # covers 9 under the local light, with the tracer colour scaled by 180/200.
    frame, _, labels, stats = _one_blob_frame(floor=180)
    assert _cover(frame, labels, stats)[0] == pytest.approx(9 * (180 - 50) / (180 - 45))


@pytest.mark.parametrize("areas, expect", [
    ([100, 98, 103, 200, 300, 2, 3], [0, 1, 2]),          # speckle (2, 3 px) is not counted
    ([100, 98, 103, 200], None),                          # fewer than five real blobs
    ([100, 100, 400, 500, 600], None),                    # fewer than three singles
    ([74, 100, 150, 151, 100, 100], [1, 2, 4, 5]),        # −25 % … +50 % of the 20th percentile
])
def test_single_tracers_by_hand(areas, expect):
    from filament_lab_tracker.segment import single_tracers

    got = single_tracers(np.array(areas, float), 100.0)
    assert (got is None and expect is None) or got.tolist() == expect


def _reference_coverage(frame, labels, stats, ks, chain, clear, floor, core):
    """blob_coverage's rule written again, whole-array with scipy.ndimage instead of the
    kernel's pixel loops: the box grown by 3 px (clipped to the image); the local floor the
    mean of the box's clear pixels when there are at least 8, else the frame's; the tracer
    colour under the same light; each taken pixel's α = (p − f)·e/|e|² clipped to [0, 1],
    summed; a pixel is taken when it is the blob's, or free floor (no blob, no filament) with a
    blob pixel within 2 px and no other blob's within 1 px."""
    from scipy import ndimage

    frame = frame.astype(np.float64)
    height, width = labels.shape
    out = []
    for k in ks:
        x, y, w, h = (int(v) for v in stats[k, :4])
        box = (slice(max(y - 3, 0), min(y + h + 3, height)),
               slice(max(x - 3, 0), min(x + w + 3, width)))
        clear_px = frame[box][clear[box] > 0]
        local = clear_px.mean(axis=0) if len(clear_px) >= 8 else floor
        e = core * (local.mean() / floor.mean()) - local
        if e @ e < 100.0:
            out.append(np.nan)
            continue
        own = labels == k
        near = ndimage.maximum_filter(own, size=5, mode="constant", cval=False)
        other = ndimage.maximum_filter((labels != 0) & ~own, size=3, mode="constant",
                                       cval=False)
        take = own | ((labels == 0) & (chain == 0) & near & ~other)
        alpha = np.clip((frame[box] - local) @ e / (e @ e), 0.0, 1.0)
        out.append(float(alpha[take[box]].sum()))
    return np.array(out)


@pytest.mark.parametrize("seed", range(12))
def test_coverage_equals_a_second_implementation_on_coloured_frames(seed):
    """Random coloured frames (floor and tracer differ in each channel by a different amount,
    so a channel read for another shows), blobs of unequal width and height, some touching
    the image's edges, a filament stripe, a floor that changes across the frame (so the box's
    size moves the local floor), pixel mixes beyond 0 and 1 (both clips): the kernel equals the
    whole-array reading of the same rule to 1e-9."""
    import cv2
    from filament_lab_tracker.segment import blob_coverage

    rng = np.random.default_rng(seed)
    height, width = 36, 44
    floor = np.array([40.0, 120.0, 200.0])
    core = np.array([210.0, 60.0, 25.0])
    yy, xx = np.mgrid[0:height, 0:width]
    ramp = (0.8 + 0.4 * xx / width + 0.1 * yy / height)[..., None]
    alpha = rng.uniform(-0.4, 0.3, (height, width))
    mask = np.zeros((height, width), np.uint8)
    for _ in range(6):
        w, h = int(rng.integers(2, 7)), int(rng.integers(2, 7))
        x = int(rng.choice([0, 1, int(rng.integers(0, width - w)), width - w]))
        y = int(rng.choice([0, 2, int(rng.integers(0, height - h)), height - h]))
        mask[y:y + h, x:x + w] = 1
    alpha[mask > 0] = rng.uniform(0.7, 1.4, int(mask.sum()))
    ring = cv2.dilate(mask, np.ones((5, 5), np.uint8)) & ~mask
    alpha[ring > 0] = rng.uniform(-0.3, 1.2, int(ring.sum()))  # partial tracer around blobs
    frame = np.clip(ramp * ((1 - alpha[..., None]) * floor + alpha[..., None] * core), 0, 255)
    frame = np.rint(frame + rng.normal(0, 3, frame.shape)).clip(0, 255).astype(np.uint8)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    chain = np.zeros((height, width), np.uint8)
    chain[:, int(rng.integers(5, width - 5))] = 1
    clear = ((cv2.dilate(mask, np.ones((3, 3), np.uint8)) == 0) & (chain == 0)
             & (rng.random((height, width)) < 0.7)).astype(np.uint8)
    ks = np.arange(1, len(stats))
    got = blob_coverage(frame, labels, stats, ks, chain, clear, floor, core)
    expected = _reference_coverage(frame, labels, stats, ks, chain, clear, floor, core)
    assert np.isnan(got).tolist() == np.isnan(expected).tolist()
    assert got[~np.isnan(got)] == pytest.approx(expected[~np.isnan(expected)], rel=1e-9,
                                                abs=1e-9)
    assert (~np.isnan(got)).sum() >= 1


def test_coverage_boundaries_by_hand():
    """Contrast of exactly 10 grey levels (|e|² = 100) is read (under 10 is not); a box with
    exactly 8 clear pixels takes its own floor (7 would take the frame's); a blob without
    contrast does not stop the blobs after it."""
    from filament_lab_tracker.segment import blob_coverage

    floor, core = np.array([100.0, 100.0, 100.0]), np.array([110.0, 100.0, 100.0])
    frame = np.full((30, 30, 3), 100, np.uint8)
    labels = np.zeros((30, 30), np.int32)
    labels[5:7, 5:7] = 1  # blob 1: 2 × 2, pure tracer colour
    frame[5:7, 5:7] = (110, 100, 100)
    labels[20:22, 20:22] = 2
    frame[20:22, 20:22] = (110, 100, 100)
    stats = np.array([[0, 0, 30, 30, 0], [5, 5, 2, 2, 4], [20, 20, 2, 2, 4]], np.int64)
    chain = np.zeros((30, 30), np.uint8)
    clear = np.zeros((30, 30), np.uint8)  # no clear pixel: the frame's floor, light 1
    got = blob_coverage(frame, labels, stats, np.array([1, 2]), chain, clear, floor, core)
    assert got.tolist() == [4.0, 4.0]  # |e|² = 100 exactly: read
    dim = np.array([109.0, 100.0, 100.0])
    frame[5:7, 5:7] = (109, 100, 100)
    got = blob_coverage(frame, labels, stats, np.array([1, 2]), chain, clear, floor, dim)
    assert np.isnan(got[0]) and np.isnan(got[1])  # 9 grey levels: no reading for either
    # Blob 1 near a strip of floor at 60 grey: with 8 clear pixels in its box its own floor
    # (60) is read, with 7 the frame's (100); blob 2, listed first, has none and keeps the
    # frame's. The kernel equals the second implementation either way, and the two differ.
    core = np.array([200.0, 100.0, 100.0])
    frame[2, 2:10] = 60
    got = {}
    for n_clear in (8, 7):
        clear[:] = 0
        clear[2, 2:2 + n_clear] = 1
        ks = np.array([2, 1])
        got[n_clear] = blob_coverage(frame, labels, stats, ks, chain, clear, floor, core)
        expected = _reference_coverage(frame, labels, stats, ks, chain, clear, floor, core)
        assert got[n_clear] == pytest.approx(expected, rel=1e-12), n_clear
    assert got[8][0] == got[7][0] == pytest.approx(0.4)  # 2 × 2 pixels at α = 0.1
    assert got[8][1] != pytest.approx(got[7][1])
    # A local floor of 5 grey dims blob 1's tracer colour to 5 levels above it: no reading,
    # and blob 2 after it is still read.
    frame[2, 2:10] = 5
    clear[2, 2:10] = 1
    got = blob_coverage(frame, labels, stats, np.array([1, 2]), chain, clear, floor, core)
    assert np.isnan(got[0]) and got[1] == pytest.approx(0.4)


def test_single_tracers_boundaries():
    """The speckle cut is at least 35 % of the nominal area (35 of 100 is real); the singles
    are 0.75 … 1.5 of the 20th percentile, both ends included; the 20th percentile, not the
    21st, sets them."""
    from filament_lab_tracker.segment import single_tracers

    # Real (at least 35): 35, 40, 40, 60, 200, 200; the 20th percentile is the second, 40;
    # singles 30 … 60. 35 is exactly the cut, 60 exactly 1.5 × 40; 30 is speckle.
    areas = np.array([35.0, 40.0, 40.0, 30.0, 60.0, 200.0, 200.0, 10.0])
    assert single_tracers(areas, 100.0).tolist() == [0, 1, 2, 4]
    # Real 48, 64, 80, 200, 200, 200: the 20th percentile is 64 (the 21st 64.8), and 48 is
    # exactly 0.75 × 64, a single; by the 21st it would not be.
    areas = np.array([200.0, 48.0, 64.0, 80.0, 200.0, 200.0])
    assert single_tracers(areas, 100.0).tolist() == [1, 2, 3]


def test_rounding_respects_the_slack_exactly():
    """A step to a count exactly ``slack`` from its estimate is allowed (1.5 → 1 with slack
    0.5); one beyond it is not."""
    assert constrained_counts([1.5, 1.0], 2, slack=0.5).tolist() == [1, 1]
    assert constrained_counts([1.5, 1.0], 2, slack=0.49).tolist() == [2, 1]
