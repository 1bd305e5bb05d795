# κ → ℓ_p/ℓ_c for each filament length: the table `filament-lab compare` starts from
# (sim_node/filament_lab_sim/data/calibration.csv, made from this sweep by sweeps/make_calibration.py).
# ℓ_p is the tangent-correlation length of the paper's definition, measured with the paper's
# N_t = 600 tracers in the D = 50 σ arena, over 1 000 τ̃ (1 000 frames) per run.
# Run from the repository root:  filament-lab sweep sweeps/calibration.yaml
preset: paper
duration: 1000
checkpoint_every: 250
out: sweeps/calibration
set:
  record_every: 1
grid:
  n_beads: [9, 18, 28, 37]
  kappa: [0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0]
