# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 3 through the home pose.
name: x23-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.20689238460755371, y: 0.1457361223714988, alpha: -0.1824298640494566}}
goal:  {mode: 3, pose: {x: -0.13749250620071518, y: 0.1314738945976558, alpha: 0.00212078274624361}}
