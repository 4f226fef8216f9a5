# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36, min |det B|/eps_B 108.
name: m1-random-19
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.035506613269139786, y: 0.03983153239660714, z: 0.11672922481134279}}
goal:  {mode: 1, pose: {x: -0.23928613742201965, y: 0.11230938101189991, z: 0.21286249368509114}}
