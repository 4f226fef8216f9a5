# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-29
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
    x: 0.3438671139013515
    y: -0.2811000885080993
    alpha: -0.6395406878480567
goal:
  mode: 2
  pose:
    x: -0.005667110192112856
    y: -0.2758963141589617
    alpha: -0.5313401158720196
pose_bounds:
  alpha:
  - -0.6595406878480568
  - -0.5113401158720196
