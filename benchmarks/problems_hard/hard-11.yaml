# hard (stroke): the Ruckig rest-to-rest motion fails the verifier (attempt 1 (40 knots): segment 0 (mode 2): dk_branch at t = 0.616710 s, segment 0); robot {'d1': 0.6, 'd2': 1.1, 'd3': 0.12, 'd4': 0.08, 'l': 1.05}
name: hard-11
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
  - - 0.9369587740661569
    - 1.4423786934090246
  - - -3.0
    - 3.0
  - - -3.0
    - 3.0
start:
  mode: 2
  pose:
    x: 0.32729738137002595
    y: 0.07221528272064742
    alpha: 0.3454086049595462
goal:
  mode: 2
  pose:
    x: -0.12132827392903431
    y: 0.2942943622980055
    alpha: -0.8887028228877563
