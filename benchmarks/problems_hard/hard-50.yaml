# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-50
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
    x: -0.03233451760062073
    y: 0.15170700028411632
    alpha: 1.132927558322249
goal:
  mode: 2
  pose:
    x: 0.3405921922639745
    y: -0.06916835507355565
    alpha: 1.3051306007745276
pose_bounds:
  alpha:
  - 1.1129275583222489
  - 1.3251306007745276
