# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 2 through the home pose.
name: x32-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.043479656778635745, y: 0.22168284340995764, alpha: -0.09209017264997421}}
goal:  {mode: 2, pose: {x: -0.08006513585414526, y: -0.06558878256882711, alpha: 0.32300949856374195}}
