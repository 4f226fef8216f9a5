# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 23.1, min |det B|/eps_B 84.8.
name: m3-random-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.17047454472133344, y: -0.25453716936934695, alpha: 0.22010064741229574}}
goal:  {mode: 3, pose: {x: -0.19768484424038252, y: -0.1247510754669359, alpha: 0.09093843173421101}}
