"""bags.values: the two predicates every check of a user's number goes through, by hand."""

import math

import pytest
from bags.values import is_real, is_whole


@pytest.mark.parametrize("value,whole,real", [
    (0, True, True), (-3, True, True), (10**30, True, True),
    (600.0, False, True), (2.5, False, True), (-0.0, False, True),
    (True, False, False), (False, False, False),
    (math.nan, False, False), (math.inf, False, False), (-math.inf, False, False),
    ("3", False, False), (None, False, False), ([1], False, False),
])
def test_by_hand(value, whole, real):
    assert is_whole(value) is whole and is_real(value) is real
