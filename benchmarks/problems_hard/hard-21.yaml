# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-21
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
    x: -0.18269419483946844
    y: -0.002951058196441758
    alpha: -0.5976455720612595
goal:
  mode: 2
  pose:
    x: 0.2360957597126564
    y: -0.08533183842284514
    alpha: 0.32377796299965333
pose_bounds:
  alpha:
  - -0.6176455720612595
  - 0.34377796299965335
