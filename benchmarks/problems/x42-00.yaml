# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 2 through the home pose.
name: x42-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.14252638204983756, z: 0.26022458111300323, alpha: -0.27802345401046924}}
goal:  {mode: 2, pose: {x: 0.17275026797864457, y: -0.14697657616733495, alpha: 0.20782623554058577}}
