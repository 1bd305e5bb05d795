"""Simulated sources: the Brownian-dynamics engine (engine.py, run.py) and the sweeping model
(sweeping.py)."""
