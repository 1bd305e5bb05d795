"""filament_lab_bags.params: one row per node parameter, its check, its descriptor and its table
row.

The check is what both the start value and ``ros2 param set`` go through (the real
``ros2 param`` run in tests/test_ros2_cli.py); here each rule is pinned by a hand case.
"""

import math

import pytest
from filament_lab_bags.params import STRING_ARRAY, Param, markdown_table
from filament_lab_bags.values import range_words


@pytest.mark.parametrize("row,value,expected", [
    (Param(name="rate", default=1.0, positive=True, description="."), 2, 2.0),
    (Param(name="rate", default=1.0, positive=True, description="."), 1e-300, 1e-300),
    (Param(name="depth", default=100, minimum=1, description="."), 6e2, 600),
    (Param(name="port", default=1, minimum=0, maximum=65535, description="."), 65535, 65535),
    (Param(name="port", default=1, minimum=0, maximum=65535, description="."), 0, 0),
    (Param(name="source", default="0", description="."), 3, "3"),
    (Param(name="kind", default="auto", choices=("auto", "file"), description="."), "file",
     "file"),
    (Param(name="loop", default=False, description="."), True, True),
    (Param(name="topics", default=STRING_ARRAY, description="."), ["/a", "b"], ["/a", "b"]),
    (Param(name="topics", default=STRING_ARRAY, description="."), None, []),
])
def test_a_good_value_comes_back_as_its_type(row, value, expected):
    got = row.check(value)
    assert got == expected and type(got) is type(expected)


@pytest.mark.parametrize("row,value,words", [
    (Param(name="rate", default=1.0, positive=True, description="."), 0.0,
     "parameter rate must be positive, got 0.0"),
    (Param(name="rate", default=1.0, positive=True, description="."), math.nan,
     "parameter rate must be a finite number, got nan"),
    (Param(name="rate", default=1.0, description="."), True,
     "parameter rate must be a finite number, got True"),
    (Param(name="rate", default=1.0, description="."), "2",
     "parameter rate must be a finite number, got '2'"),
    (Param(name="depth", default=100, minimum=1, description="."), 0,
     "parameter depth must be at least 1, got 0"),
    (Param(name="depth", default=100, minimum=1, description="."), 2.5,
     "parameter depth must be a whole number, got 2.5"),
    (Param(name="wait", default=0, minimum=0, description="."), -1,
     "parameter wait must be non-negative, got -1"),
    (Param(name="port", default=1, minimum=0, maximum=65535, description="."), 65536,
     "parameter port must be from 0 to 65535, got 65536"),
    (Param(name="link", default=1.2, positive=True, maximum=10.0, description="."), 10.5,
     "parameter link must be positive and at most 10, got 10.5"),
    (Param(name="kind", default="auto", choices=("auto", "file"), description="."), "File",
     "parameter kind must be one of auto, file, got 'File'"),
    (Param(name="source", default="0", description="."), 2.5,
     "parameter source must be text, got 2.5"),
    (Param(name="loop", default=False, description="."), 1,
     "parameter loop must be true or false, got 1"),
    (Param(name="bag", default="", required=True, description="The bag to play."), "",
     "parameter bag is required: The bag to play."),
    (Param(name="topics", default=STRING_ARRAY, description="."), "/chain",
     "parameter topics must be a list of texts, got '/chain'"),
])
def test_a_bad_value_is_one_message(row, value, words):
    with pytest.raises(ValueError) as err:
        row.check(value)
    assert str(err.value) == words


@pytest.mark.parametrize("low,high,positive,words", [
    (None, None, True, "positive"), (None, 5.0, True, "positive and at most 5"),
    (0, None, False, "non-negative"), (1, None, False, "at least 1"),
    (None, 3, False, "at most 3"), (0, 10, False, "from 0 to 10"), (None, None, False, ""),
])
def test_range_words(low, high, positive, words):
    assert range_words(low, high, positive=positive) == words


def test_the_descriptor_gives_description_unit_range_and_read_only():
    pytest.importorskip("rcl_interfaces")
    live = Param(name="refresh_period_s", default=1.0, unit="s", positive=True, live=True,
                 description="Period of the refresh.").descriptor()
    assert live.description == "Period of the refresh. [s]" and not live.read_only
    assert live.dynamic_typing  # `-p refresh_period_s:=2` (an int) is taken
    (span,) = live.floating_point_range
    assert (span.from_value, span.to_value) == (0.0, math.inf)
    assert live.additional_constraints == "a finite number, positive; may change while running"
    fixed = Param(name="depth", default=100, minimum=1, description="Depth.").descriptor()
    assert fixed.read_only and not fixed.dynamic_typing
    (span,) = fixed.integer_range
    assert (span.from_value, span.to_value, span.step) == (1, 2**63 - 1, 1)
    port = Param(name="port", default=1, positive=True, maximum=9, description=".").descriptor()
    assert (port.integer_range[0].from_value, port.integer_range[0].to_value) == (1, 9)
    assert not Param(name="x", default="a", description=".").descriptor().integer_range


def test_the_reference_table_row():
    rows = markdown_table([
        Param(name="rate", default=1.0, positive=True, live=True, description="Speed."),
        Param(name="topics", default=STRING_ARRAY, description="Topics."),
        Param(name="loop", default=False, description="Again."),
        Param(name="kind", default="auto", choices=("auto", "file"), description="Kind.")])
    assert rows.splitlines()[2:] == [
        "| `rate` | float | `1` | — | a finite number, positive | yes | Speed. |",
        "| `topics` | str[] | — | — | a list of texts | no | Topics. |",
        "| `loop` | bool | false | — | true or false | no | Again. |",
        "| `kind` | str | `'auto'` | — | text, one of auto, file | no | Kind. |"]


def test_every_node_table_is_complete():
    """Every row of every node has a description, no name twice, and every number row of the
    nodes' own a range (the engine's come from filament_lab_sim.model.RANGES)."""
    pytest.importorskip("rclpy")
    from filament_lab_analysis.node import PARAMETERS as ANALYSIS
    from filament_lab_bags.recorder import PARAMETERS as RECORDER
    from filament_lab_bags.replay import PARAMETERS as REPLAY
    from filament_lab_sim.node import parameters
    from filament_lab_tracker.node import PARAMETERS as TRACKER

    for table in (ANALYSIS, RECORDER, REPLAY, TRACKER, parameters("paper"), parameters("robot")):
        names = [p.name for p in table]
        assert len(names) == len(set(names))
        for p in table:
            assert p.description.strip(), p.name
            if not p.required:
                assert p.check(p.default) is not None, p.name
    sim = {p.name: p for p in parameters("robot")}
    assert sim["n_beads"].default == 10 and sim["preset"].default == "robot"
    assert sim["kappa"].range_rule() == "non-negative"
    assert sim["arena_diameter"].range_rule() == "positive and at most 5000"
    assert not any(p.live for p in parameters() if p.name not in ("duration",
                                                                   "real_time_factor"))
