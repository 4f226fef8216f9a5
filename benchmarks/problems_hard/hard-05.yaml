# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-05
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
    x: 0.006852886043561102
    y: -0.17397172538232877
    alpha: -0.8153634728251384
goal:
  mode: 2
  pose:
    x: -0.06838756493192721
    y: 0.17387944250017623
    alpha: -1.2907932772924928
pose_bounds:
  alpha:
  - -1.3107932772924928
  - -0.7953634728251384
