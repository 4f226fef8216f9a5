# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 38.9, min |det B|/eps_B 3.31.
name: m1-boundary-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.13700098452079046, y: -0.2613310930599555, z: -0.1507415136227077}}
goal:  {mode: 1, pose: {x: 0.8082664442642198, y: 0.017879326076208568, z: 0.24954461459092214}}
