# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 26.1, min |det B|/eps_B 110.
name: m4-random-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.2124502797785916, z: 0.201685310647522, alpha: 0.39999052911162747}}
goal:  {mode: 4, pose: {y: -0.15407150158431496, z: 0.09590770495278966, alpha: -0.3727115533238767}}
