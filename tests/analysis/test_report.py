"""filament_lab_analysis.report: the HTML report's table says what the summary holds, open ends
included
(the rest of the report is checked through `filament-lab reprocess` in test_reference_bags)."""

from filament_lab_analysis.report import _value


def test_the_forecast_with_its_interval():
    summary = {"s_L_forecast": 12.34567, "s_L_forecast_low": 9.876, "s_L_forecast_high": 15.01}
    assert _value(summary, "s_L_forecast") == "12.35 (95 %: 9.88 … 15)"


def test_a_forecast_whose_interval_has_no_high_end():
    """The level reached lies above the forecast's interval: no high end (it crashed the
    report of growth.mcap once: None formatted as a number)."""
    summary = {"s_L_forecast": 5.0, "s_L_forecast_low": 5.0, "s_L_forecast_high": None}
    assert _value(summary, "s_L_forecast") == (
        "5 (95 %: 5 … none, the level reached lies above it)")


def test_a_forecast_without_interval_and_an_unsaturated_s_L():
    assert _value({"s_L_forecast": 5.0}, "s_L_forecast") == "5"
    assert _value({"s_L": None, "s_L_observed": 3.0}, "s_L") == (
        "— (not saturated; the level reached is s_L_observed)")
