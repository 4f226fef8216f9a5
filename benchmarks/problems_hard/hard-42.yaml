# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-42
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
    x: -0.19035813639268895
    y: 0.17146632432983794
    alpha: -1.1583191792880199
goal:
  mode: 2
  pose:
    x: 0.3158625900459029
    y: 0.2771532780998979
    alpha: 0.53739440588159
pose_bounds:
  alpha:
  - -1.1783191792880199
  - 0.5573944058815901
