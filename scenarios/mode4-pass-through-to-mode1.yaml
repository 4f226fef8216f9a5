# Mode 4 through two waypoints passed at speed (stop: false) to a stop, then a switch to mode
# 1 (manifold policy): pass-through waypoints between stops of a cross-mode plan.
name: mode4-pass-through-to-mode1
limits:
  max_velocity: [1.0, 1.0, 0.8]
  max_acceleration: [5.0, 5.0, 4.0]
  max_jerk: 50.0
  stroke: [-2.0, 2.0]
transitions: {policy: manifold, dwell: 0.5}
start: {mode: 4, pose: {y: 0.0, z: 0.1, alpha: 0.1}}
waypoints:
  - {mode: 4, pose: {y: 0.1, z: 0.2, alpha: 0.05}, stop: false}
  - {mode: 4, pose: {y: 0.2, z: 0.15, alpha: -0.1}, stop: false}
  - {mode: 4, pose: {y: 0.25, z: 0.2, alpha: 0.0}}
goal: {mode: 1, pose: {x: 0.1, y: 0.2, z: 0.2}}
