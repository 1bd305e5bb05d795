"""filament_lab_bags.yamlfile: users' YAML read as YAML 1.2, checked against PyYAML and Python's
float()."""

from __future__ import annotations

import math
import re

import pytest
import yaml
from filament_lab_bags.errors import FilamentLabError
from filament_lab_bags.yamlfile import MAX_VALUES, TooLargeError, load_yaml, parse_yaml
from hypothesis import given, settings
from hypothesis import strategies as st

#: e-notation without a dot: the one place where YAML 1.1 (PyYAML) and 1.2 disagree on numbers.
E_NOTATION = re.compile(r"[-+]?[0-9]+[eE][-+]?[0-9]+")

plain_text = st.text(max_size=12).filter(lambda s: not E_NOTATION.fullmatch(s.strip()))
values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10**15, 10**15),
              st.floats(allow_nan=False), plain_text),
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(plain_text, inner, max_size=4)),
    max_leaves=12)


@settings(max_examples=200, deadline=None)
@given(values)
def test_what_pyyaml_writes_reads_back_the_same(value):
    """Every file PyYAML writes (the tests', calibrate's) means the same to the 1.2 reader."""
    text = yaml.safe_dump({"v": value})
    assert parse_yaml(text) == yaml.safe_load(text)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from(["e", "E"]), st.sampled_from(["", "+", "-"]),
       st.integers(0, 300), st.sampled_from(["", "-", "+"]))
def test_e_notation_is_a_number(mantissa, e, exp_sign, exponent, sign):
    """``2e-2`` is Python's float("2e-2"), where PyYAML would give the text '2e-2'."""
    written = f"{sign}{mantissa}{e}{exp_sign}{exponent}"
    got = parse_yaml(f"v: {written}\n")["v"]
    assert isinstance(got, float) and got == float(written), (written, got)
    assert yaml.safe_load(f"v: {written}\n")["v"] == written  # what 1.1 does


def test_hand_cases():
    got = parse_yaml("a: 2e-2\nb: 6E2\nc: 1.0e-3\nd: 12\ne: '1e3'\nf: .inf\ng: 1e\nh: true\n"
                     "i: ~\nj: [1e1, x]\n")
    assert got == {"a": 0.02, "b": 600.0, "c": 0.001, "d": 12, "e": "1e3", "f": math.inf,
                   "g": "1e", "h": True, "i": None, "j": [10.0, "x"]}
    assert isinstance(got["d"], int)


@pytest.mark.parametrize("text,words", [
    ("a: 1\na: 2\n", "not valid YAML (key 'a' is given twice, again on line 2)"),
    # ruamel's own message showed both as "[]" (a fifth outside read)
    ("x: 0\nset: [1]\nset: [2]\n", "not valid YAML (key 'set' is given twice, again on line 3)"),
    ("a: [1\n", "not valid YAML (line 2: expected ',' or ']'"),
    ("a: !!python/object/apply:os.system [ls]\n", "could not determine a constructor"),
    ("a: " + "[" * 5000 + "]" * 5000 + "\n", "not a sweep file: nested too deep"),
    ("a: &a [*a]\n", f"more than {MAX_VALUES:,} values"),
    ("a: &a [x, x, x, x, x, x, x, x, x, x]\n"
     + "".join(f"{c}: &{c} [{', '.join([f'*{p}'] * 10)}]\n" for p, c in zip("abcd", "bcde")),
     f"more than {MAX_VALUES:,} values"),
])
def test_bad_files_are_one_line(tmp_path, text, words):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(FilamentLabError) as err:
        load_yaml(path, error=FilamentLabError, what="sweep file")
    message = str(err.value)
    assert words in message and "\n" not in message, message


def test_aliases_within_the_limit_are_kept():
    """Anchors are for reuse: a grid written once and named twice is not refused."""
    got = parse_yaml("k: &k [0.01, 0.1, 1.0]\ngrid: {kappa: *k}\nagain: *k\n")
    assert got["grid"]["kappa"] == got["again"] == [0.01, 0.1, 1.0]
    with pytest.raises(TooLargeError):
        parse_yaml("v: [" + ", ".join(["1"] * MAX_VALUES) + "]\n")
