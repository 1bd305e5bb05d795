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
