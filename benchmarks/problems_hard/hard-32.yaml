# hard (wide): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-32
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
    x: -0.16210736019391217
    y: 0.2294770111847953
    alpha: -1.2462258621851827
goal:
  mode: 2
  pose:
    x: 0.13156923720811908
    y: -0.0933640095629403
    alpha: 0.06939500578411728
