# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.556, min |det B|/eps_B 5.83.
name: m4-singular-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.39969905143774903, z: 0.9625081433720102, alpha: -1.229906205780245}}
goal:  {mode: 4, pose: {y: -0.31746463883321346, z: -0.1778143085120718, alpha: -1.4821144846674554}}
