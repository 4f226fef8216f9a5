# hard (wide): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-35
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
    x: 0.2896672133813446
    y: 0.010796802886110957
    alpha: -0.10031491967884332
goal:
  mode: 2
  pose:
    x: -0.07765342404236636
    y: 0.14940695170149043
    alpha: -0.8737763325250082
