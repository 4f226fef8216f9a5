# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 28.8, min |det B|/eps_B 97.6.
name: m4-random-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.28562818956208497, z: 0.19416625740599835, alpha: 0.020039200427287462}}
goal:  {mode: 4, pose: {y: -0.23634911873791625, z: 0.01877446339667077, alpha: -0.15490369842503393}}
