# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-44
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
    x: 0.09571275913953298
    y: 0.20410115518280997
    alpha: 0.8845044453641493
goal:
  mode: 2
  pose:
    x: 0.29351256769480827
    y: 0.08765428486951254
    alpha: 0.9768973918911215
pose_bounds:
  alpha:
  - 0.8645044453641493
  - 0.9968973918911215
