# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 19.3, min |det B|/eps_B 73.5.
name: m4-random-22
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.09628795002698887, z: -0.07989223594014916, alpha: -0.7400827405698793}}
goal:  {mode: 4, pose: {y: -0.2764329098915744, z: 0.10428814253305019, alpha: -0.6999114645259494}}
