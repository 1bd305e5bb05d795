# sim_node parameters for the 'worm' preset (the values are the preset's; edit to taste).
# Lengths in σ (bead diameter), times in τ̃; length_unit_m and time_unit_s give SI.
# duration: τ̃, 0 = until stopped; real_time_factor: 0 = as fast as possible.
sim_node:
  ros__parameters:
    preset: worm
    n_beads: 18
    n_tracers: 120
    kappa: 1.0
    f_p: 1.0
    arena_diameter: 25.0
    n_reinjectors: 0
    tracer_diameter: 0.5
    record_every: 0.5
    length_unit_m: 0.0014
    time_unit_s: 3.4
    seed: 0
    topology: linear
    duration: 0.0
    real_time_factor: 0.0
    wait_for_subscribers: 0
