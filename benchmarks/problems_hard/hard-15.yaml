# hard (wide): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-15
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
    x: 0.07844381503157916
    y: -0.07031305864063742
    alpha: -0.10107339031115914
goal:
  mode: 2
  pose:
    x: -0.1683917438586596
    y: 0.2511820529592516
    alpha: -1.3555745211468435
