# The paper's whole simulation grid (Methods): N = 9, 18, 28, 37 × κ = 0.01 … 10 (ten values,
# log-spaced as filament_lab_sim.presets.PAPER_GRID) × N_t = 50, 100, 250, 500, 600 × 5 replicas,
# each run to its plateau (s_L to 10 %) or 30 000 τ̃. Not run here: see its --dry-run estimate
# in the README. On a cluster: python docs/slurm_sweep.py sweeps/paper_grid.yaml --partition …
preset: paper
duration: 6000
until_plateau:
  max_duration: 30000
  s_L_rel_err: 0.1
checkpoint_every: 1000
out: sweeps/paper_grid
replicas: 5
set:
  record_every: 1
grid:
  n_beads: [9, 18, 28, 37]
  kappa: [0.01, 0.0215, 0.0464, 0.1, 0.2154, 0.4642, 1.0, 2.1544, 4.6416, 10.0]
  n_tracers: [50, 100, 250, 500, 600]
