# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 27.9, min |det B|/eps_B 38.3.
name: m4-random-23
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.26287881295855736, z: -0.16764424903882202, alpha: 0.22990145009893337}}
goal:  {mode: 4, pose: {y: 0.1650439803696187, z: 0.09421858454017329, alpha: -0.24786779604086961}}
