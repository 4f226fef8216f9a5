# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0925, min |det B|/eps_B 53.5.
name: m2-singular-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.28230776817886283, y: 0.13988903652724805, alpha: -0.998658051240974}}
goal:  {mode: 2, pose: {x: 0.37090957623238197, y: -0.37947729334362856, alpha: 2.2940673985092985}}
