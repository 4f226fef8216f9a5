# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-55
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
    x: -0.027275757709579462
    y: -0.040721297009871926
    alpha: 0.0024473063311832854
goal:
  mode: 3
  pose:
    x: 0.27304949674105433
    y: -0.22408174254490798
    alpha: 0.17190635478175997
pose_bounds:
  alpha:
  - -0.017552693668816715
  - 0.19190635478175996
