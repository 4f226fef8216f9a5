# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-40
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
    x: 0.10511051701652158
    y: 0.25849016508225814
    alpha: -0.8375999636041513
goal:
  mode: 2
  pose:
    x: 0.3373589369071608
    y: 0.10497923696602962
    alpha: -0.8404359842555482
pose_bounds:
  alpha:
  - -0.8604359842555482
  - -0.8175999636041513
