# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-06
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
    x: -0.11246070231831676
    y: 0.2042024615713421
    alpha: -0.31987623138157373
goal:
  mode: 2
  pose:
    x: 0.34181408674370917
    y: 0.23753973797394284
    alpha: 0.44554906148709095
pose_bounds:
  alpha:
  - -0.33987623138157375
  - 0.46554906148709096
