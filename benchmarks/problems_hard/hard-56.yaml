# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-56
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
  - - -3.0
    - 3.0
  - - 0.3671486310926509
    - 0.5604874517277187
start:
  mode: 2
  pose:
    x: 0.3029707725353704
    y: 0.0206255448986139
    alpha: -0.8900149961615433
goal:
  mode: 2
  pose:
    x: 0.0903631986763358
    y: 0.09142918491948332
    alpha: -0.4997083766230638
