# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 23.3, min |det B|/eps_B 89.8.
name: m2-random-17
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1239221610796668, y: 0.056675991308301366, alpha: 0.6025095963290366}}
goal:  {mode: 2, pose: {x: -0.07538434348988415, y: -0.11668759982643098, alpha: 0.3615320070365531}}
