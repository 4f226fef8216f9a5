# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-17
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
    x: 0.07424742447278598
    y: -0.09845493227319727
    alpha: 1.277536397976128
goal:
  mode: 2
  pose:
    x: -0.19740088096604896
    y: 0.1921205160288248
    alpha: -0.6505576325272906
pose_bounds:
  alpha:
  - -0.6705576325272906
  - 1.297536397976128
