# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-20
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
    x: -0.09846821544649198
    y: -0.09069882288399267
    alpha: 1.3330669177588512
goal:
  mode: 2
  pose:
    x: -0.20567161624163638
    y: 0.07320289570553423
    alpha: 1.253636115002989
pose_bounds:
  alpha:
  - 1.233636115002989
  - 1.3530669177588512
