# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.8, min |det B|/eps_B 92.6.
name: m1-random-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.20684027546521094, y: 0.26287348052505116, z: 0.13323432140939662}}
goal:  {mode: 1, pose: {x: 0.08981202299928942, y: -0.039733724741297605, z: 0.0027550753768019187}}
