"""The design's pinned defaults (design.md, "Definitions the paper leaves open"), in a module
that imports nothing, so that ``filament-lab --help`` can show them without loading numba."""

#: Tracers closer than ``DEFAULT_LINK_FACTOR × tracer_diameter`` are linked: touching, with room
#: for the WCA soft contact at 2^(1/6) σ and for tracking noise.
DEFAULT_LINK_FACTOR = 1.2
#: Past ten tracer diameters a "link" is no contact: every tracer of a dense arena is one cluster.
MAX_LINK_FACTOR = 10.0
