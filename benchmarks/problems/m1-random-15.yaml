# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 40.9, min |det B|/eps_B 52.6.
name: m1-random-15
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.20425536710173753, y: -0.10252406159210806, z: -0.08704073959836311}}
goal:  {mode: 1, pose: {x: 0.004874625310744063, y: 0.1605576643504692, z: -0.13934246160785807}}
