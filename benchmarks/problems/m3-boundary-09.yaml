# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 25.8, min |det B|/eps_B 5.83.
name: m3-boundary-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.2823380920902412, y: -0.2233790238386221, alpha: 0.9520362402826228}}
goal:  {mode: 3, pose: {x: -0.4915711627143764, y: 0.16681836809089656, alpha: 1.2594848395407787}}
