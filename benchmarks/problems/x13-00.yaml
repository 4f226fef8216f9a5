# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 3 through the home pose.
name: x13-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.24846902674992183, y: 0.11583253773210178, z: 0.1690680457538724}}
goal:  {mode: 3, pose: {x: 0.18055146500774122, y: -0.06820583036136646, alpha: -0.050207657746320966}}
