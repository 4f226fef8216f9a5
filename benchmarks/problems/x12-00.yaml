# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 1 -> mode 2 through the home pose.
name: x12-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.10624275869362232, y: 0.08782893826383631, z: 0.2198089597348607}}
goal:  {mode: 2, pose: {x: 0.2933080651450268, y: 0.24490810377728173, alpha: 0.1751655520908677}}
