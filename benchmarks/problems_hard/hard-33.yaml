# hard (wide): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): det_a_margin at t = 0.066101 s, segmen); robot {'d1': 0.5, 'd2': 1.0, 'd3': 0.1, 'd4': 0.1, 'l': 1.0}
name: hard-33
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
    x: 0.16765821979988282
    y: 0.16828733917189465
    alpha: -1.1422816509172176
goal:
  mode: 2
  pose:
    x: 0.33058968014648527
    y: 0.045690843206964205
    alpha: 0.12075948584459373
