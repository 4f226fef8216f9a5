# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-00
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
    x: 0.040826420665353524
    y: -0.06235040161419769
    alpha: 0.6840183148320169
goal:
  mode: 2
  pose:
    x: -0.08369889072002484
    y: -0.02002730740833314
    alpha: 0.7152798519939845
pose_bounds:
  alpha:
  - 0.6640183148320169
  - 0.7352798519939845
