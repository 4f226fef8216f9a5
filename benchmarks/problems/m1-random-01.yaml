# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 43.5, min |det B|/eps_B 26.4.
name: m1-random-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.008224512212667456, y: 0.23472196870220247, z: -0.18458063926955792}}
goal:  {mode: 1, pose: {x: -0.17573299706102607, y: -0.21813132589651113, z: -0.15523353316839145}}
