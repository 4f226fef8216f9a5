# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-34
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
    x: -0.1750906313223045
    y: 0.1864675841960341
    alpha: -0.17478612618905576
goal:
  mode: 3
  pose:
    x: 0.25847706411281507
    y: -0.08225324489868255
    alpha: -0.012561844487064877
pose_bounds:
  alpha:
  - -0.19478612618905575
  - 0.007438155512935123
