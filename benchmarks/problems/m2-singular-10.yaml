# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.283, min |det B|/eps_B 21.6.
name: m2-singular-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.20605863156345805, y: 0.3513790889092785, alpha: -1.0096153739665246}}
goal:  {mode: 2, pose: {x: 0.5278282712103339, y: -0.31891902875964323, alpha: 2.5345163845476595}}
