# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 4 through the home pose.
name: x34-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.12016163367871857, y: 0.2727378670745954, alpha: -0.3341713232807253}}
goal:  {mode: 4, pose: {y: 0.21559108900246265, z: -0.10347845552487905, alpha: -0.12809181076269527}}
