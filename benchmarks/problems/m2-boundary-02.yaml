# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 5.07, min |det B|/eps_B 4.
name: m2-boundary-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5984448025706968, y: 0.05576443368244338, alpha: -0.5124577244237172}}
goal:  {mode: 2, pose: {x: -0.16988606192408917, y: -0.038538737125549616, alpha: 1.0177889414600232}}
