# hard (wide): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-25
robot:
  d1: 0.5
  d2: 1.0
  d3: 0.1
  d4: 0.1
  l: 1.0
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
    x: -0.014200120789049364
    y: -0.14281025639735548
    alpha: -1.175982727874627
goal:
  mode: 2
  pose:
    x: 0.2270982702143315
    y: -0.15267662846695487
    alpha: 1.2270021655265508
