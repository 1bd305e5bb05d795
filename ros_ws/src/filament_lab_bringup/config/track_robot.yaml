# Tracking config (filament-lab track / tracker_node `config`) for the bristle-bot arena:
# 45 mm bots with blue tops, 20 mm dark tracers, 1.2 m arena. Tune the HSV ranges with a frame
# of your camera (OpenCV HSV: H 0–179, S and V 0–255).
system: robot
arena_diameter_m: 1.2
tracer_diameter_m: 0.020
bead_diameter_m: 0.045
n_beads: 10
chain_hsv: [[95, 120, 80], [125, 255, 255]]
tracer_hsv: [[0, 0, 0], [179, 255, 90]]
