"""Counting helpers of tracker_node.segment, against hand cases and brute force."""

import itertools

import numpy as np
import pytest
from tracker_node.segment import constrained_counts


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
    from tracker_node.segment import blob_coverage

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
    from tracker_node.segment import blob_coverage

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
    from tracker_node.segment import single_tracers

    got = single_tracers(np.array(areas, float), 100.0)
    assert (got is None and expect is None) or got.tolist() == expect
