# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-18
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
    x: 0.11194255212884086
    y: 0.06953744241375748
    alpha: 0.9576612830811677
goal:
  mode: 2
  pose:
    x: -0.18450875890824608
    y: 0.07195603934529171
    alpha: 0.5120783247682441
pose_bounds:
  alpha:
  - 0.4920783247682441
  - 0.9776612830811677
