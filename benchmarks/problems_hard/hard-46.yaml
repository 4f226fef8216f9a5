# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-46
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
    x: -0.11289681532340387
    y: 0.2050153559254671
    alpha: -1.0905878260115294
goal:
  mode: 2
  pose:
    x: 0.313224592485967
    y: -0.08042004023729676
    alpha: 1.1787861594091944
pose_bounds:
  alpha:
  - -1.1105878260115294
  - 1.1987861594091944
