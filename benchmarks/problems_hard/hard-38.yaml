# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-38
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
    x: 0.24595272103292742
    y: -0.06359357508229133
    alpha: 0.4296926850918996
goal:
  mode: 2
  pose:
    x: -0.10133392618270248
    y: 0.1853745019712147
    alpha: -0.7721888249616763
pose_bounds:
  alpha:
  - -0.7921888249616763
  - 0.44969268509189964
