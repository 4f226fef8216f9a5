# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 11.5, min |det B|/eps_B 89.5.
name: m2-random-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.13690370804125535, y: 0.19481838262540935, alpha: -0.6275947936524475}}
goal:  {mode: 2, pose: {x: 0.07729591879398007, y: -0.0023782111813785978, alpha: 0.21359826852102826}}
