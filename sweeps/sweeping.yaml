# The sweeping model's master curve (Fig. 4's black circles): ⟨s⟩_L against W/L on the paper's
# 100 × 100 torus with N_t = 800, W = 2w + 1 from 3 to 17 cells, three seeds each.
# Seconds to run:  filament-lab sweep sweeps/sweeping.yaml
model: sweeping
duration: 3000
out: sweeps/sweeping
replicas: 3
set:
  L: 100
  n_tracers: 800
grid:
  w: [1, 2, 3, 5, 8]
