# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-01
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
    x: -0.1965662968608537
    y: -0.2847395258501998
    alpha: -1.0467416988903595
goal:
  mode: 2
  pose:
    x: 0.09325017881928627
    y: -0.2397342934452319
    alpha: -0.963863387905578
pose_bounds:
  alpha:
  - -1.0667416988903595
  - -0.943863387905578
