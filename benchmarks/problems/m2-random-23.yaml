# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 17.4, min |det B|/eps_B 72.6.
name: m2-random-23
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.11644076263389397, y: -0.1557809621533554, alpha: 0.25751954882818207}}
goal:  {mode: 2, pose: {x: 0.29248356919676194, y: 0.10427468721674493, alpha: 0.9366676274612089}}
