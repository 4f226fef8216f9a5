# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 37.3, min |det B|/eps_B 76.8.
name: m1-random-06
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.04163754050194096, y: -0.20043291798756147, z: -0.0682480820167804}}
goal:  {mode: 1, pose: {x: 0.12694858756553257, y: 0.018353070888438128, z: 0.05589584269507836}}
