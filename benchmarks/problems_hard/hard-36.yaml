# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-36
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
    x: 0.23649513058141525
    y: 0.17651237287492333
    alpha: -0.9608448278530742
goal:
  mode: 2
  pose:
    x: 0.029781186077139032
    y: -0.11601759326261601
    alpha: -0.8264265345451127
pose_bounds:
  alpha:
  - -0.9808448278530743
  - -0.8064265345451127
