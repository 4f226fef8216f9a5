# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-58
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
    x: 0.06583335669279894
    y: 0.10596435263142023
    alpha: -0.9773799949085951
goal:
  mode: 2
  pose:
    x: 0.2413091178389013
    y: -0.03798952519323956
    alpha: -0.4600904550741137
pose_bounds:
  alpha:
  - -0.9973799949085951
  - -0.4400904550741137
