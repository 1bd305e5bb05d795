"""The paper's quantities from frames of tracer and bead positions; imports no ROS.

clusters (cluster sizes), distribution (P(s) and its fit), growth (⟨s⟩(t) and Smoluchowski
fits), conformation (tangent correlation, ℓ_p), footprint (sweep width W), spatial (⟨r⟩, t*),
pipeline (frames → time series and summary, online and offline alike), report (figures).
"""

__version__ = "0.1.0"

#: The package's modules (each imported by name: the package imports none of them).
__all__ = [
    "cli", "clusters", "conformation", "defaults", "distribution", "footprint", "forecast",
    "growth", "live_view", "node", "pipeline", "report", "reprocess", "spatial", "summary",
]
