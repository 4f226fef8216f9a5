# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 4 through the home pose.
name: x34-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.14442730776750118, y: 0.10386609388781098, alpha: 0.05074982305871045}}
goal:  {mode: 4, pose: {y: -0.21671179429878484, z: 0.09764420989132155, alpha: -0.655295814330068}}
