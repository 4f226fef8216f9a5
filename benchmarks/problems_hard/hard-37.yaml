# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-37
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
    x: 0.32297515508069397
    y: -0.23872223376863108
    alpha: -0.5834213481086905
goal:
  mode: 2
  pose:
    x: 0.19303431924106507
    y: -0.02262236982395327
    alpha: -0.9009210184976377
pose_bounds:
  alpha:
  - -0.9209210184976377
  - -0.5634213481086905
