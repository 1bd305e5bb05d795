"""filament-lab's workflows: what spans the simulator and the analysis (sweep, compare, figures),
and the ``filament-lab`` command line that dispatches to every package's subcommands.

This package sits on top of the four others, so that no source (sim_node, tracker_node) imports
the sink (analysis).
"""
