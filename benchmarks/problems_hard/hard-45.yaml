# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-45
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
    x: -0.10894497175289486
    y: -0.1799148971392151
    alpha: 0.1067733319549411
goal:
  mode: 2
  pose:
    x: 0.21173344203417166
    y: -0.1578039168261425
    alpha: 0.794894111845168
pose_bounds:
  alpha:
  - 0.0867733319549411
  - 0.814894111845168
