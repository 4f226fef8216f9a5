# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-62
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
    x: 0.19988885839582382
    y: 0.14808859421226694
    alpha: 0.13842067471458908
goal:
  mode: 2
  pose:
    x: 0.011645530266263082
    y: 0.2669956101326481
    alpha: -1.0297240759064468
pose_bounds:
  alpha:
  - -1.0497240759064468
  - 0.15842067471458907
