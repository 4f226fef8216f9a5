# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.52, min |det B|/eps_B 88.7.
name: m3-random-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.14550491472300675, y: -0.13160747411946874, alpha: 0.16678079909508503}}
goal:  {mode: 3, pose: {x: -0.02766103251780988, y: 0.08111418744921117, alpha: 0.47985788115417993}}
