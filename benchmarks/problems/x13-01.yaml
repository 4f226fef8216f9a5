# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 3 through the home pose.
name: x13-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.19525468189204648, y: 0.20544901741827287, z: -0.11536335740120657}}
goal:  {mode: 3, pose: {x: 0.04932565350893023, y: -0.026428247491493195, alpha: 0.39152103280944195}}
