# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.521, min |det B|/eps_B 9.12.
name: m3-singular-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.3575758947111982, y: -0.27616705160619237, alpha: 1.6740523402709}}
goal:  {mode: 3, pose: {x: -0.5884898528853755, y: -0.329838852778921, alpha: 0.24619116681576791}}
