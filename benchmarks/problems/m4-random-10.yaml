# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 24.8, min |det B|/eps_B 109.
name: m4-random-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.26334640769987905, z: 0.12705255918238245, alpha: 0.7726825779059674}}
goal:  {mode: 4, pose: {y: 0.14664411284132628, z: 0.0853935921872328, alpha: 0.07527058221342597}}
