# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.34, min |det B|/eps_B 85.3.
name: m3-random-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.053864580302411036, y: 0.14755539338919887, alpha: 0.45782028273643627}}
goal:  {mode: 3, pose: {x: -0.16498937374873468, y: 0.11594858701587357, alpha: 0.4649876046424223}}
