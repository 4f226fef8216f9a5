# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-10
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
  - - 0.6301291749570785
    - 1.127547555251861
  - - -3.0
    - 3.0
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: -0.33158858293846794
    y: 0.10896180201876493
    alpha: 0.2612996061367958
goal:
  mode: 2
  pose:
    x: -0.1597302206515365
    y: -0.29202098612914146
    alpha: 1.2292740678681757
