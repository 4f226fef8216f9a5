# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.27, min |det B|/eps_B 5.44.
name: m4-boundary-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.32551905336473286, z: 0.8246266514979828, alpha: -0.7811848525665673}}
goal:  {mode: 4, pose: {y: -0.3777222127291882, z: -0.199333718888294, alpha: -0.9381654768668607}}
