# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35.4, min |det B|/eps_B 120.
name: m1-random-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.06236270235056218, y: -0.131470491385432, z: 0.24726742260457335}}
goal:  {mode: 1, pose: {x: -0.0157877880449947, y: -0.23143346748362686, z: 0.19480537391565333}}
