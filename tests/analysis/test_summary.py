"""The typed run record: read back from what each output writes, with its types."""

import pytest
from filament_lab_analysis.summary import RunSummary


def test_from_a_summary_json_a_live_summary_and_a_table_row():
    summary = {"system": "robot", "n_frames": 41, "duration_s": 20.0, "n_tracers": 120,
               "n_beads": 10, "arena_diameter_m": 1.2, "lc_m": 0.405, "s_L": 3.5,
               "s_L_err": 0.2, "s_norm_L": 3.5 / 120, "growth": {"saturated": True},
               "lp_m": 0.1, "lp_over_lc": 0.1 / 0.405, "W_m": None, "psd": {}, "extra": 1}
    record = RunSummary.from_dict(summary)
    assert record.saturated is True and record.W_m is None and record.n_beads == 10
    assert record.lc_over_D == pytest.approx(0.405 / 1.2)
    # A sweep.csv row is text: numbers, empty fields and True/False come back typed.
    row = {k: ("" if v is None else str(v)) for k, v in record.row().items()}
    again = RunSummary.from_dict({**row, "n_tracers": "120", "n_beads": "10",
                                  "arena_diameter_m": "1.2", "lc_m": "0.405"})
    assert again.row() == record.row()
    assert RunSummary.from_dict({"growth": {"saturated": False}}).saturated is False
    assert RunSummary().lc_over_D is None
    assert set(record.to_dict()) == set(RunSummary.names())
