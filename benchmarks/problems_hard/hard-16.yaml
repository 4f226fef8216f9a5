# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-16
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
    x: 0.23347125241088773
    y: 0.019781445968368117
    alpha: 0.5198331227936464
goal:
  mode: 2
  pose:
    x: -0.1032053466570213
    y: 0.05236422547634112
    alpha: 0.5545939150083259
pose_bounds:
  alpha:
  - 0.49983312279364633
  - 0.5745939150083259
