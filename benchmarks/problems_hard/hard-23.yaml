# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-23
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
  - - 1.1223216237448854
    - 1.1928973341972682
  - - -3.0
    - 3.0
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: 0.014000378698783067
    y: 0.03511484692427447
    alpha: -0.6201244600209933
goal:
  mode: 2
  pose:
    x: -0.07876078111260332
    y: 0.03438362706080039
    alpha: -1.3059182028176135
