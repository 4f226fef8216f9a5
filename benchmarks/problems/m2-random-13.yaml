# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 44.5, min |det B|/eps_B 89.5.
name: m2-random-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1172253758554182, y: -0.17144444249360916, alpha: 0.9308378532455195}}
goal:  {mode: 2, pose: {x: 0.07589132500670787, y: -0.07222891388973418, alpha: 0.5822354701131107}}
