# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-28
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
    x: 0.17262727383045473
    y: -0.19978375006391497
    alpha: 0.4271665327658476
goal:
  mode: 2
  pose:
    x: -0.05750334976030341
    y: 0.22764480246642532
    alpha: 0.33146995060707884
pose_bounds:
  alpha:
  - 0.3114699506070788
  - 0.4471665327658476
