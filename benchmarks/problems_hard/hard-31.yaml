# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-31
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
    x: 0.22603904659007001
    y: -0.187220015046358
    alpha: 1.3285317768357823
goal:
  mode: 2
  pose:
    x: -0.13935570612019116
    y: -0.21595361235656974
    alpha: -0.3939543181606462
pose_bounds:
  alpha:
  - -0.4139543181606462
  - 1.3485317768357823
