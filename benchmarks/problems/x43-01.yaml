# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 3 through the home pose.
name: x43-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.1291538814014061, z: 0.038686875838945145, alpha: 0.24613190447904665}}
goal:  {mode: 3, pose: {x: -0.12474508849801454, y: 0.04034281696036912, alpha: 0.4041938071390033}}
