# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.84, min |det B|/eps_B 4.29.
name: m2-boundary-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.33888476933581635, y: -0.23037856387390418, alpha: -1.0897304781470276}}
goal:  {mode: 2, pose: {x: 0.5979030599772355, y: -0.3713251284121481, alpha: -1.089286046633564}}
