# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 4 through the home pose.
name: x14-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.023600807620381914, y: -0.020704761290686324, z: -0.09862717761135936}}
goal:  {mode: 4, pose: {y: 0.16309931879504808, z: 0.04270094277279457, alpha: -0.010858675901424975}}
