"""Simulated sources: the sweeping model (sweeping.py) and, with issue 3, the Brownian-dynamics engine."""
