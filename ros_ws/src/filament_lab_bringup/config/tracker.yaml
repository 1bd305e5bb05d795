# tracker_node parameters; `config` (a track_*.yaml) and `source` are set by arena.launch.py.
tracker_node:
  ros__parameters:
    fps: 30.0                 # polling rate when the source does not report one
    annotate: true            # publish /tracker/image
    reconnect_max_s: 8.0      # longest back-off between reconnection attempts
