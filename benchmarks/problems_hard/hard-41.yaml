# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): pose_bound at t = 0.239848 s, segment ); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-41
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
    x: -0.1315484950291462
    y: -0.29269394396994924
    alpha: -0.6756220700650463
goal:
  mode: 2
  pose:
    x: 0.1370840130918648
    y: 0.025282751880906285
    alpha: -0.47458841942969665
pose_bounds:
  alpha:
  - -0.6956220700650463
  - -0.45458841942969663
