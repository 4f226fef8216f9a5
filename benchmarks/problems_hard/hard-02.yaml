# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-02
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
    x: 0.2562474796724406
    y: -0.24912073868272572
    alpha: -0.527925822014221
goal:
  mode: 3
  pose:
    x: -0.24967741695215884
    y: 0.12713352038732012
    alpha: -0.3723446498018108
pose_bounds:
  alpha:
  - -0.547925822014221
  - -0.3523446498018108
