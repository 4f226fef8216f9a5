# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.1, min |det B|/eps_B 90.1.
name: m1-random-23
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.018128503393779194, y: 0.06162931523088433, z: 0.1336790190042772}}
goal:  {mode: 1, pose: {x: -0.15493383936549343, y: 0.23025560637219705, z: 0.008535082332041144}}
