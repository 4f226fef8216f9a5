# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 4 through the home pose.
name: x24-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.07316067526825226, y: 0.08233908655887989, alpha: 0.738070505661276}}
goal:  {mode: 4, pose: {y: -0.17544314642765754, z: -0.016982471446779, alpha: 0.10540766568929227}}
