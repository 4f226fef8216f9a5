# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0799, min |det B|/eps_B 1.29; leaves the workspace.
name: m3-singular-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.04612971483760697, y: -0.21377564954123507, alpha: -2.941991856730271}}
goal:  {mode: 3, pose: {x: -0.07165834638881097, y: -0.30056488960412014, alpha: 0.23559832821391202}}
