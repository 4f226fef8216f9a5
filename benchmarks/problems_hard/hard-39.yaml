# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-39
robot:
  d1: 0.45
  d2: 0.95
  d3: 0.1
  d4: 0.12
  l: 0.95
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
    x: -0.14424655016507854
    y: 0.21601037873408307
    alpha: 0.0461152831188647
goal:
  mode: 2
  pose:
    x: 0.2999568631959999
    y: 0.060907696218960194
    alpha: 0.21379808155710034
pose_bounds:
  alpha:
  - 0.026115283118864702
  - 0.23379808155710033
