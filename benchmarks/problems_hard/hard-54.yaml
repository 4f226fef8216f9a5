# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-54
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
    x: -0.23446677171396546
    y: 0.1656224249408948
    alpha: -0.37367402601231814
goal:
  mode: 2
  pose:
    x: 0.0646812381379076
    y: -0.09181554110566373
    alpha: 1.1930401260838477
pose_bounds:
  alpha:
  - -0.39367402601231816
  - 1.2130401260838477
