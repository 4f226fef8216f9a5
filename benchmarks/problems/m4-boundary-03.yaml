# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.76, min |det B|/eps_B 3.46.
name: m4-boundary-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.052829171355872784, z: 0.7799299574151639, alpha: 0.5175805827418793}}
goal:  {mode: 4, pose: {y: -0.04611028241549142, z: 0.9715279430422614, alpha: 1.097779446095589}}
