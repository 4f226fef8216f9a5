# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-48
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
  mode: 3
  pose:
    x: -0.14703449356828846
    y: 0.04596887498049157
    alpha: 0.43509073142628985
goal:
  mode: 3
  pose:
    x: 0.2257479253449743
    y: 0.12982289200162028
    alpha: 0.5903922183342855
pose_bounds:
  alpha:
  - 0.4150907314262898
  - 0.6103922183342855
