# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-51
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
    x: -0.09657134518363417
    y: -0.1864891389927706
    alpha: 0.5989961333792838
goal:
  mode: 3
  pose:
    x: 0.08236687003111687
    y: -0.1697673559215519
    alpha: 0.5612957337054173
pose_bounds:
  alpha:
  - 0.5412957337054173
  - 0.6189961333792838
