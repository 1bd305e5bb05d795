# recorder parameters. `output` (the bag directory; never overwritten) is set by the launch files.
recorder:
  ros__parameters:
    topics: [""]              # empty: every topic except /rosout and /parameter_events
    flush_every_s: 1.0        # kill -9 loses at most this much
    discovery_period_s: 0.5
    depth: 100
    compress: true
