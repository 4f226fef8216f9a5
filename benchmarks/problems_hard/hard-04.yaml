# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-04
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
    x: -0.18928181079917789
    y: 0.00876067956914034
    alpha: 0.5679536654185964
goal:
  mode: 2
  pose:
    x: -0.07950346111076695
    y: -0.03043991419979175
    alpha: 0.9540136005646387
pose_bounds:
  alpha:
  - 0.5479536654185964
  - 0.9740136005646387
