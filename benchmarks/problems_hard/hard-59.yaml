# hard (wide): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-59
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
    x: 0.328367938762106
    y: -0.04665439911414282
    alpha: -0.21166994245785564
goal:
  mode: 2
  pose:
    x: 0.004716246573573224
    y: 0.2978403181718802
    alpha: -0.9497669444797874
