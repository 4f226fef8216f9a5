# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-27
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
  mode: 3
  pose:
    x: 0.2609861847312562
    y: -0.12370138216575607
    alpha: -0.5545141473071823
goal:
  mode: 3
  pose:
    x: -0.2733019065391626
    y: -0.14221728686605248
    alpha: -0.7894102063816205
pose_bounds:
  alpha:
  - -0.8094102063816205
  - -0.5345141473071823
