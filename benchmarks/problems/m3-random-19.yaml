# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.36, min |det B|/eps_B 90.2.
name: m3-random-19
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.06345456199627075, y: -0.1598635464982827, alpha: 0.4801694006718301}}
goal:  {mode: 3, pose: {x: -0.10176495675924101, y: -0.1918397397355438, alpha: 0.34849210714873113}}
