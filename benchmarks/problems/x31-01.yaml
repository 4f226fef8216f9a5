# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 3 -> mode 1 through the home pose.
name: x31-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.04686415350399936, y: -0.26219285057893776, alpha: 0.4402118226007604}}
goal:  {mode: 1, pose: {x: -0.16532928914422557, y: 0.03273607147430824, z: 0.14383578782503936}}
