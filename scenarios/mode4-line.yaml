# Task-space straight lines in mode 4 (planar y, z with a rotation alpha about z; x locked at
# 0): the platform's pose (y, z, alpha) follows the straight segment from each stop to the
# next, every row within path_tolerance (1e-5 l, 1e-5 rad) of it, timed jerk-limited
# time-optimally along the line under the per-actuator limits.
name: mode4-line
limits:
  max_velocity: [1.0, 1.0, 0.8]
  max_acceleration: [5.0, 5.0, 4.0]
  max_jerk: 50.0
  stroke: [-2.0, 2.0]
start: {mode: 4, pose: {y: 0.0, z: 0.1, alpha: 0.1}}
waypoints:
  - {mode: 4, pose: {y: 0.2, z: 0.2, alpha: -0.2}, path: line}
goal: {mode: 4, pose: {y: 0.05, z: 0.3, alpha: 0.0}, path: line}
