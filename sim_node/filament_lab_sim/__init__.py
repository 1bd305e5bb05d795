"""Simulated sources: the Brownian-dynamics engine (engine.py, run.py) and the sweeping model
(sweeping.py)."""

#: The package's modules (each imported by name: the package imports none of them).
__all__ = [
    "cli", "engine", "geometry", "model", "node", "presets", "run", "sweeping", "topology",
    "toybag",
]
