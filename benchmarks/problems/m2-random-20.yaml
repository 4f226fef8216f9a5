# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.1, min |det B|/eps_B 79.3.
name: m2-random-20
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.03673925006473322, y: -0.02863749678865063, alpha: -0.33174342013870284}}
goal:  {mode: 2, pose: {x: 0.2526588787029078, y: -0.10515922631959812, alpha: 0.030436679369781894}}
