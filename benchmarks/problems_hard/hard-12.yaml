# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-12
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
    x: 0.08374570950215432
    y: 0.09691668552662924
    alpha: -0.7380162138379525
goal:
  mode: 3
  pose:
    x: -0.25743732627682947
    y: -0.03496586136913066
    alpha: -0.6708904917479225
pose_bounds:
  alpha:
  - -0.7580162138379525
  - -0.6508904917479225
