# hard (pose_bounds): the Ruckig rest-to-rest motion fails the verifier (shortcut refused); robot {'d1': 0.45, 'd2': 0.95, 'd3': 0.1, 'd4': 0.12, 'l': 0.95}
name: hard-09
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
    x: 0.25452997019694834
    y: -0.190990337357946
    alpha: 0.9871116769824813
goal:
  mode: 2
  pose:
    x: -0.16012082873004252
    y: 0.02355168913225686
    alpha: 0.5796443507826299
pose_bounds:
  alpha:
  - 0.5596443507826299
  - 1.0071116769824813
