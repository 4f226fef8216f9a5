# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.6, min |det B|/eps_B 41.1.
name: m1-random-16
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.16336479583820035, y: -0.16527432026968958, z: -0.14700875275295977}}
goal:  {mode: 1, pose: {x: 0.15521663892424414, y: 0.28075985923024155, z: 0.12675102695933677}}
