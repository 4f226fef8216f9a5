# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-30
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
    x: -0.08146276034963881
    y: -0.09637520804662034
    alpha: 0.5928755305520753
goal:
  mode: 3
  pose:
    x: 0.2383932869432835
    y: 0.1534319970493585
    alpha: 0.4790415151404325
pose_bounds:
  alpha:
  - 0.45904151514043245
  - 0.6128755305520753
