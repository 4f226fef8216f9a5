# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-03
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
    x: 0.05333898508891488
    y: 0.07032259420925491
    alpha: -0.14844405394383764
goal:
  mode: 2
  pose:
    x: -0.19238917670785047
    y: 0.13552631439835233
    alpha: -0.10043513944677818
pose_bounds:
  alpha:
  - -0.16844405394383763
  - -0.08043513944677817
