# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): pose_bound at t = 0.321759 s, segment ); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-26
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
    x: -0.2322543371922083
    y: 0.25039115298689724
    alpha: 0.0021941083235932357
goal:
  mode: 2
  pose:
    x: 0.13972716394430473
    y: -0.19077688637048495
    alpha: -0.07347620172079883
pose_bounds:
  alpha:
  - -0.09347620172079883
  - 0.022194108323593236
