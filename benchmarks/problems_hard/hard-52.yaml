# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-52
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
  mode: 3
  pose:
    x: 0.2641308505791819
    y: 0.10355910717639688
    alpha: 0.6028268262942996
goal:
  mode: 3
  pose:
    x: -0.10779973580919802
    y: 0.12765769558890594
    alpha: 0.5684782853884879
pose_bounds:
  alpha:
  - 0.5484782853884879
  - 0.6228268262942996
