# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-13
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
    x: -0.21762450479915513
    y: -0.17808921494256819
    alpha: 1.0119035809326924
goal:
  mode: 2
  pose:
    x: 0.05342591270421321
    y: -0.046632816788786335
    alpha: 0.7699065379576369
pose_bounds:
  alpha:
  - 0.7499065379576368
  - 1.0319035809326924
