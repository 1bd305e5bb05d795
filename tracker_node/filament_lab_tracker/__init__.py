"""Camera tracking of filaments and tracers into the contract topics: arena circle and scale,
colour segmentation, splitting of touching tracers, the ordered midline (head first)."""

#: The package's modules (each imported by name: the package imports none of them).
__all__ = [
    "arena", "calibrate", "cli", "config", "midline", "node", "preview", "segment", "video",
]
