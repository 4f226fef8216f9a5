# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-49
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
    x: 0.2891710473776673
    y: -0.2912099833559445
    alpha: 0.3352138758891454
goal:
  mode: 2
  pose:
    x: 0.007116885181199295
    y: -0.05352154151303379
    alpha: -0.5708377957808343
pose_bounds:
  alpha:
  - -0.5908377957808343
  - 0.35521387588914544
