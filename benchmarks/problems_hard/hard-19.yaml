# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-19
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
    x: 0.31403026312328064
    y: 0.19196690606869243
    alpha: -0.03993274632367738
goal:
  mode: 2
  pose:
    x: -0.21388065738681233
    y: 0.06889498781089526
    alpha: 0.24596269509585
pose_bounds:
  alpha:
  - -0.059932746323677386
  - 0.26596269509585
