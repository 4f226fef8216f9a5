# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): working_mode at t = 0.262500 s, segmen); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-57
robot:
  d1: 0.6
  d2: 1.1
  d3: 0.12
  d4: 0.08
  l: 1.05
working_mode:
- 1
- 1
- 1
limits:
  max_velocity: 1.0
  max_acceleration: 5.0
  max_jerk: 50.0
  stroke:
  - - -3.0
    - 3.0
  - - 0.7273967785605069
    - 1.2278550323969712
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: 0.32321052702126885
    y: 0.17766719121140429
    alpha: -0.7942835397983822
goal:
  mode: 2
  pose:
    x: -0.11105157553699818
    y: -0.27145850361698726
    alpha: -0.27044559669080526
