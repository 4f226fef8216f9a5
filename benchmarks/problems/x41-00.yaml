# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 1 through the home pose.
name: x41-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.29340385266816266, z: 0.1687551131324994, alpha: 0.44613055199657214}}
goal:  {mode: 1, pose: {x: 0.10705653389335262, y: -0.034902812259660576, z: -0.05415525780139485}}
