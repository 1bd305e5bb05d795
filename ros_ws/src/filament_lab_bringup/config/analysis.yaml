# analysis_node parameters. Windows are in frames of the source (a frame = one /chain + /tracers
# pair); periods in seconds of the node's clock (simulated time with use_sim_time).
analysis_node:
  ros__parameters:
    link_factor: 1.2          # tracers touch below link_factor × tracer diameter
    window_frames: 200        # rolling window for ℓ_p and the pooled P(s)
    max_W_windows: 20         # W: median of the latest sweep windows
    max_rows: 4096            # ⟨s⟩(t) history kept for the fit (thinned, never grown)
    refresh_period_s: 1.0     # ℓ_p, W, t*, the ⟨s⟩(t) fit and /analysis/summary
    marker_period_s: 0.2      # /analysis/markers (0 = off)
    reliable: false           # false: sensor-data QoS; true: nothing dropped (replays, tests)
    queue_depth: 100          # subscription depth when reliable
    max_held_frames: 50       # frames held while /arena has not arrived
