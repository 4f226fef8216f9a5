# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0842, min |det B|/eps_B 45.5.
name: m2-singular-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.2796783293090599, y: -0.21889388179636013, alpha: -1.009315193576612}}
goal:  {mode: 2, pose: {x: 0.4166097328426799, y: -0.29905563657620376, alpha: 2.24970327222984}}
