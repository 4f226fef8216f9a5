# The example of the documentation: mode 2 to mode 4 through the home pose.
name: mode2-to-mode4
robot: {d1: 0.5, d2: 1.0, d3: 0.1, d4: 0.1, l: 1.0}
working_mode: [1, 1, 1]
limits:
  max_velocity: 1.0
  max_acceleration: 5.0
  max_jerk: 50.0
  stroke: [-3.0, 3.0]
margins:
  det_a: {1: 0.05, 2: 0.005}
  det_b: 0.01
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1, y: 0.0, alpha: 0.2}}
goal:  {mode: 4, pose: {y: 0.3, z: 0.2, alpha: -0.1}}
waypoints: []
output: {dt: 0.001}
