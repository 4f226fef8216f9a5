# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.856, min |det B|/eps_B 27.4.
name: m4-singular-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.23435552038121132, z: 0.8785352267740325, alpha: 1.9881862669173396}}
goal:  {mode: 4, pose: {y: 0.1819613586349622, z: 0.060621582743973335, alpha: 1.7131295824319643}}
