# sim_node parameters for the 'atlas_snake_slow' preset (the values are the preset's; edit to taste).
# Lengths in σ (bead diameter), times in τ̃; length_unit_m and time_unit_s give SI.
# duration: τ̃, 0 = until stopped; real_time_factor: 0 = as fast as possible.
sim_node:
  ros__parameters:
    preset: atlas_snake_slow
    n_beads: 14
    n_tracers: 120
    kappa: 3.0
    f_p: 1.0
    arena_diameter: 26.666666666666668
    n_reinjectors: 9
    tracer_diameter: 0.4444444444444445
    record_every: 1.0
    length_unit_m: 0.045
    time_unit_s: 0.13
    seed: 0
    topology: snake
    topology_args: '{"head_f_p": 0.3}'
    duration: 0.0
    real_time_factor: 0.0
    wait_for_subscribers: 0
