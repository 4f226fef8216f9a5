# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.2, min |det B|/eps_B 114.
name: m4-random-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.10824232157429914, z: 0.27727901168749575, alpha: -0.10113374338166548}}
goal:  {mode: 4, pose: {y: 0.202647791715236, z: 0.1291000264977072, alpha: 0.02407978099267749}}
