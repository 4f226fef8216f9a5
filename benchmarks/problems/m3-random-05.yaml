# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 33.2, min |det B|/eps_B 91.2.
name: m3-random-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.05665592851616863, y: 0.05670576055476395, alpha: -0.43153407631752505}}
goal:  {mode: 3, pose: {x: -0.048239135610882666, y: -0.20356148853638123, alpha: 0.04760740288167753}}
