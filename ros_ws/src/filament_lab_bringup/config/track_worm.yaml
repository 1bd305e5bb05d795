# Tracking config for the blackworm dish: a thin dark worm, 0.7 mm sand grains, 35 mm dish, 20 fps.
system: worm
arena_diameter_m: 0.035
tracer_diameter_m: 0.0007
bead_diameter_m: 0.0008
n_beads: 18
chain_hsv: [[0, 0, 0], [179, 255, 110]]
tracer_hsv: [[5, 60, 120], [30, 255, 235]]
gap_close: 0.3
