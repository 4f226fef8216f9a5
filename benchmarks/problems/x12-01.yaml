# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 2 through the home pose.
name: x12-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.040859020771464805, y: -0.2063420037480881, z: 0.248411496289008}}
goal:  {mode: 2, pose: {x: 0.21767383764119524, y: -0.027222680456153947, alpha: 0.959207453419318}}
