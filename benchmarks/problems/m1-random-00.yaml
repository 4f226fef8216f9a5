# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 38.4, min |det B|/eps_B 41.4.
name: m1-random-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.1697794094664219, y: 0.19058792138317077, z: -0.14506016871669625}}
goal:  {mode: 1, pose: {x: -0.22399337820961052, y: 0.23548394108638077, z: 0.02818576850133714}}
