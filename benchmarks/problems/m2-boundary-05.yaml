# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 71.3, min |det B|/eps_B 3.11.
name: m2-boundary-05
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.59909938825551, y: -0.3862875203058569, alpha: -0.135044215896023}}
goal:  {mode: 2, pose: {x: 0.28648195340922, y: -0.3040049848016855, alpha: 1.0828762714401639}}
