"""filament-lab's workflows: what spans the simulator and the analysis (sweep, compare, figures),
and the ``filament-lab`` command line that dispatches to every package's subcommands.

This package sits on top of the four others, so that no source (sim_node, tracker_node) imports
the sink (analysis).
"""

#: The package's modules (each imported by name: the package imports none of them).
__all__ = [
    "calibration", "claims", "cli", "commands", "compare", "figure_plots", "figure_registry",
    "figures", "forecast_error", "measure", "results", "sweep", "sweep_estimate", "sweep_run",
]
