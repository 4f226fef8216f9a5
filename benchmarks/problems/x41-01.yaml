# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 1 through the home pose.
name: x41-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.032322165056043406, z: -0.1548097451592027, alpha: 0.09509349357589991}}
goal:  {mode: 1, pose: {x: 0.24317395432312605, y: -0.04483369252656877, z: 0.13912239330423992}}
