# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 1 through the home pose.
name: x21-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.02131834657195253, y: -0.27679838909496063, alpha: -0.3018423181131613}}
goal:  {mode: 1, pose: {x: 0.05366500430622678, y: -0.24868320210425346, z: 0.11474528194853234}}
