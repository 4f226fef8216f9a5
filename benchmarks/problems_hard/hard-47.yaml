# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-47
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
    x: -0.15621272573988748
    y: 0.21659444870216688
    alpha: 0.8282109701553209
goal:
  mode: 2
  pose:
    x: 0.2149399503258661
    y: -0.10418192959864245
    alpha: 1.336935003115725
pose_bounds:
  alpha:
  - 0.8082109701553208
  - 1.356935003115725
