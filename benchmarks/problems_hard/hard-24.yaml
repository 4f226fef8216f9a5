# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-24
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
    x: 0.2969875501743927
    y: 0.09086202407670885
    alpha: 0.9604102817156135
goal:
  mode: 2
  pose:
    x: -0.18692756792193585
    y: 0.283963239663988
    alpha: 0.3781477100612074
pose_bounds:
  alpha:
  - 0.3581477100612074
  - 0.9804102817156135
