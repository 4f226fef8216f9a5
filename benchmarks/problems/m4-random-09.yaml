# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 21.9, min |det B|/eps_B 122.
name: m4-random-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.1828329359423539, z: 0.2435159361699865, alpha: -0.2914873456384782}}
goal:  {mode: 4, pose: {y: 0.20648417077225262, z: 0.27391585458708617, alpha: -0.5129292997328685}}
