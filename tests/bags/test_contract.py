import json

import pytest
from filament_lab_bags.contract import Arena
from filament_lab_bags.errors import ContractError

GOOD = {"system": "sim", "arena_diameter_m": 0.5, "tracer_diameter_m": 0.005, "n_tracers": 600,
        "bead_diameter_m": 0.01, "n_beads": 37, "contour_length_m": 0.36, "kappa": 1.0}


def test_round_trip_keeps_extra_keys():
    arena = Arena.from_json(json.dumps(GOOD))
    assert arena.n_beads == 37 and arena.extra == {"kappa": 1.0}
    assert Arena.from_json(arena.to_json()) == arena
    assert arena.arena_radius_m == 0.25


def test_zero_tracers_is_valid():
    assert Arena.from_dict({**GOOD, "n_tracers": 0}).n_tracers == 0


@pytest.mark.parametrize("change, words", [
    ({"n_beads": 0}, "n_beads"),
    ({"tracer_diameter_m": -1.0}, "tracer_diameter_m must be positive"),
    ({"arena_diameter_m": 0}, "arena_diameter_m must be positive"),
    ({"bead_diameter_m": float("nan")}, "finite"),
    ({"n_tracers": 2.5}, "n_tracers"),
    ({"n_tracers": True}, "n_tracers"),
    ({"system": "lab"}, "system"),
    ({"contour_length_m": 0.0}, "contour_length_m"),
])
def test_bad_values_are_named(change, words):
    with pytest.raises(ContractError, match=words):
        Arena.from_dict({**GOOD, **change})


def test_missing_keys_are_listed():
    data = dict(GOOD)
    del data["n_beads"], data["system"]
    with pytest.raises(ContractError, match="system, n_beads"):
        Arena.from_dict(data)


def test_not_json():
    with pytest.raises(ContractError, match="not valid JSON"):
        Arena.from_json("{nope")
