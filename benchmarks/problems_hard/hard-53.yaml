# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-53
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
  - - 1.2429932229338723
    - 1.396683864171653
  - - -3.0
    - 3.0
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: 0.08124701891710828
    y: 0.15514848201395132
    alpha: -0.891869175136646
goal:
  mode: 2
  pose:
    x: -0.11051393424779282
    y: 0.25249674929864646
    alpha: -0.8477313409408
