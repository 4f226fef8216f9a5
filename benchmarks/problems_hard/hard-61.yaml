# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-61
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
    x: -0.17310866789450124
    y: -0.175126629817821
    alpha: -0.859392188337102
goal:
  mode: 2
  pose:
    x: 0.07185088188330152
    y: -0.19884412878257895
    alpha: 0.1293738084485745
pose_bounds:
  alpha:
  - -0.879392188337102
  - 0.14937380844857448
