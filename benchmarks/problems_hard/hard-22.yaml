# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-22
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
    x: 0.2874968787111034
    y: -0.06935051385944296
    alpha: 0.4291365381886445
goal:
  mode: 2
  pose:
    x: -0.16376361931866157
    y: 0.11477979746769601
    alpha: -0.1794904823912571
pose_bounds:
  alpha:
  - -0.19949048239125708
  - 0.4491365381886445
