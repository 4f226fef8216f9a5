# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 34.5, min |det B|/eps_B 92.7.
name: m2-random-15
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.018485771703875775, y: 0.25257873461087815, alpha: -0.3059642057772787}}
goal:  {mode: 2, pose: {x: 0.0439410145008543, y: 0.19547755504005854, alpha: 0.8291665434163558}}
