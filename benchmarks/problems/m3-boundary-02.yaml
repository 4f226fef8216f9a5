# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 54.9, min |det B|/eps_B 3.3.
name: m3-boundary-02
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.041537573646309056, y: 0.3187114560458656, alpha: -1.2743899021218423}}
goal:  {mode: 3, pose: {x: -0.5116065563441843, y: -0.18961192171339453, alpha: -1.1451927047271369}}
