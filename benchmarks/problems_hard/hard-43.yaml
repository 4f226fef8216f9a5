# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-43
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
    x: 0.05833042562802915
    y: -0.12963102705801322
    alpha: 1.0368498286943217
goal:
  mode: 2
  pose:
    x: -0.19072734937156072
    y: -0.05415086432345356
    alpha: -0.7714864697390051
pose_bounds:
  alpha:
  - -0.7914864697390052
  - 1.0568498286943218
