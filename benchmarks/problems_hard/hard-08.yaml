# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-08
robot:
  d1: 0.45
  d2: 0.95
  d3: 0.1
  d4: 0.12
  l: 0.95
working_mode:
- 1
- 1
- 1
limits:
  max_velocity: 1.0
  max_acceleration: 5.0
  max_jerk: 50.0
start:
  mode: 2
  pose:
    x: 0.1568595004074238
    y: 0.12286970688831805
    alpha: -0.02915073078224739
goal:
  mode: 2
  pose:
    x: -0.13520077994445678
    y: -0.2938409611779051
    alpha: 0.09183662383417057
pose_bounds:
  alpha:
  - -0.049150730782247395
  - 0.11183662383417058
