# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-14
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
    x: -0.1835175740323709
    y: -0.1335593667974251
    alpha: -0.7172034596210826
goal:
  mode: 3
  pose:
    x: 0.23743360513401496
    y: 0.1853719404852306
    alpha: -0.7441384983123747
pose_bounds:
  alpha:
  - -0.7641384983123747
  - -0.6972034596210825
