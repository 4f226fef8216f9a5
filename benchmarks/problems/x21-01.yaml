# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 2 -> mode 1 through the home pose.
name: x21-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.1262811108162999, y: -0.10143711356579396, alpha: 0.5740239643138181}}
goal:  {mode: 1, pose: {x: 0.20044579737728085, y: 0.12501917021697173, z: 0.052911836892771846}}
