# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 4.95, min |det B|/eps_B 85.7.
name: m2-random-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1189901745796389, y: 0.09512986680530577, alpha: 0.8113923933901241}}
goal:  {mode: 2, pose: {x: -0.18911607430147814, y: -0.27796143112741784, alpha: 0.5954097882182567}}
