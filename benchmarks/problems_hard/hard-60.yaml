# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-60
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
    x: 0.33084499426201885
    y: 0.2988863236684837
    alpha: -1.0374863528175617
goal:
  mode: 2
  pose:
    x: 0.22224563662603392
    y: -0.08994377646161791
    alpha: -1.318114060945963
pose_bounds:
  alpha:
  - -1.338114060945963
  - -1.0174863528175617
