# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 19.4, min |det B|/eps_B 80.8.
name: m4-random-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.057042376965392355, z: 0.2852225789434449, alpha: -0.6275523849524686}}
goal:  {mode: 4, pose: {y: -0.20868048996239097, z: -0.054384784292204114, alpha: 0.550474601235299}}
