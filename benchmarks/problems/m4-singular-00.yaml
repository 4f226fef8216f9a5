# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00442, min |det B|/eps_B 8.79.
name: m4-singular-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.10854812951162529, z: 0.1804991957474893, alpha: 0.6442103537588615}}
goal:  {mode: 4, pose: {y: -0.06528812396618922, z: 0.9312588902809507, alpha: 2.402113668194307}}
