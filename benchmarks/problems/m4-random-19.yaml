# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.1, min |det B|/eps_B 18.9.
name: m4-random-19
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.17680246756628443, z: 0.08155855730434264, alpha: -0.3173803085366448}}
goal:  {mode: 4, pose: {y: 0.0661248457228435, z: -0.19204779406825034, alpha: -0.2935612620494812}}
