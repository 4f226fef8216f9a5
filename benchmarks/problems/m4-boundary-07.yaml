# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 5.45, min |det B|/eps_B 4.21.
name: m4-boundary-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.23188304940017812, z: 0.9750388392237823, alpha: -0.10677258586037341}}
goal:  {mode: 4, pose: {y: 0.33978295617938326, z: 0.12310505973991348, alpha: -0.5917211531795025}}
