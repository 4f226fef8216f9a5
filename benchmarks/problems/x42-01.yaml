# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 2 through the home pose.
name: x42-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.2700298127833611, z: 0.042516865104244406, alpha: -0.7786773603453869}}
goal:  {mode: 2, pose: {x: 0.10738712204707157, y: -0.1289535721592863, alpha: 0.6725361103822411}}
