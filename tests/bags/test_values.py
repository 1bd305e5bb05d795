"""filament_lab_bags.values: what every check of a user's number goes through, by hand: one rule
for whole
numbers (``600`` or ``6e2``) in files and on the command line alike."""

import argparse
import math

import pytest
from filament_lab_bags.values import (
    FLOAT_EXACT,
    is_real,
    is_whole,
    parse_real,
    parse_whole,
    whole,
    whole_arg,
)


@pytest.mark.parametrize("value,is_int,real", [
    (0, True, True), (-3, True, True), (10**30, True, True),
    (600.0, True, True), (2.5, False, True), (-0.0, True, True),
    (float(FLOAT_EXACT), True, True), (float(FLOAT_EXACT) * 2, False, True),
    (True, False, False), (False, False, False),
    (math.nan, False, False), (math.inf, False, False), (-math.inf, False, False),
    ("3", False, False), (None, False, False), ([1], False, False),
])
def test_by_hand(value, is_int, real):
    assert is_whole(value) is is_int and is_real(value) is real
    if is_int:
        assert type(whole(value)) is int and whole(value) == value


@pytest.mark.parametrize("text,value", [
    ("600", 600), ("6e2", 600), ("600.0", 600), (" 7 ", 7), ("-3", -3),
    ("9007199254740993", 9007199254740993),  # past 2⁵³: read as an int, not through a float
])
def test_whole_numbers_typed(text, value):
    assert parse_whole(text) == value and type(parse_whole(text)) is int


@pytest.mark.parametrize("text", ["2.5", "nan", "inf", "", "x", "１０", "٣", "0x10",
                                  "True", "1e-3", "1_0"])
def test_not_whole_numbers_typed(text):
    with pytest.raises(ValueError, match="must be a whole number"):
        parse_whole(text)
    with pytest.raises(argparse.ArgumentTypeError):
        whole_arg(text)


@pytest.mark.parametrize("text,value", [("0.5", 0.5), ("1e-3", 1e-3), ("-2", -2.0),
                                        (".5", 0.5), ("5.", 5.0), ("+1E3", 1000.0)])
def test_real_numbers_typed(text, value):
    assert parse_real(text) == value


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400", "", "x", "０.５", "1_000",
                                  "0x1p3", "1e", "."])
def test_not_real_numbers_typed(text):
    with pytest.raises(ValueError, match="must be a finite number"):
        parse_real(text)


def test_a_whole_number_past_float_precision_says_so():
    with pytest.raises(ValueError, match="1e300 is too large"):
        parse_whole("1e300")
