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
