# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 18.1, min |det B|/eps_B 90.3.
name: m2-random-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.06698206584584665, y: 0.22646544367543903, alpha: -0.677451789306986}}
goal:  {mode: 2, pose: {x: 0.12292744950012963, y: -0.07434131637894126, alpha: 0.2703213974907599}}
