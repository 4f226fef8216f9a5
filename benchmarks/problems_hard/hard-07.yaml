# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): dk_branch at t = 0.476208 s, segment 0); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-07
robot:
  d1: 0.6
  d2: 1.1
  d3: 0.12
  d4: 0.08
  l: 1.05
working_mode:
- 1
- 1
- 1
limits:
  max_velocity: 1.0
  max_acceleration: 5.0
  max_jerk: 50.0
  stroke:
  - - 0.6009932693417558
    - 0.9547250476590463
  - - -3.0
    - 3.0
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: 0.30244428051014616
    y: -0.25571739161726575
    alpha: 0.5045039060750851
goal:
  mode: 2
  pose:
    x: -0.13731437161920282
    y: -0.18106755323402807
    alpha: -0.710259620686194
