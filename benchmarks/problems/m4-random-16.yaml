# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 23, min |det B|/eps_B 59.8.
name: m4-random-16
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.2769988912960353, z: -0.12101401490411245, alpha: 0.5776859992335259}}
goal:  {mode: 4, pose: {y: 0.1754991605461163, z: 0.23211144002261197, alpha: -0.4723671121970121}}
