# A 4-segment cross-mode plan (the CLI benchmark's case): mode 1 -> (home) -> mode 2
# waypoint -> (home) -> mode 4 goal; segments: mode 1, mode 2, mode 2, mode 4.
name: four-segments
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
start: {mode: 1, pose: {x: 0.1, y: 0.0, z: 0.1}}
waypoints:
  - {mode: 2, pose: {x: 0.1, y: 0.1, alpha: 0.2}}
goal: {mode: 4, pose: {y: 0.1, z: 0.15, alpha: -0.1}}
