# A tour through all four modes with waypoints: mode 1 -> 2 -> 3 -> 4 -> 1, each waypoint
# reached at rest, every switch at the home pose.
name: tour-all-modes
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.3}
start: {mode: 1, pose: {x: 0.1, y: 0.0, z: 0.1}}
waypoints:
  - {mode: 2, pose: {x: 0.1, y: 0.1, alpha: 0.2}}
  - {mode: 3, pose: {x: -0.1, y: 0.1, alpha: -0.2}}
  - {mode: 4, pose: {y: 0.0, z: 0.15, alpha: 0.15}}
goal: {mode: 1, pose: {x: -0.1, y: 0.1, z: 0.05}}
