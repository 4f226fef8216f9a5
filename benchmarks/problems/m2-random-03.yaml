# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 25.8, min |det B|/eps_B 86.6.
name: m2-random-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.16490195462861068, y: -0.19659615514475343, alpha: -0.7938803683127644}}
goal:  {mode: 2, pose: {x: 0.010257140286059785, y: -0.20221078606385365, alpha: -0.6330742939325698}}
