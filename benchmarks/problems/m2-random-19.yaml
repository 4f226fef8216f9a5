# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 64.1, min |det B|/eps_B 73.4.
name: m2-random-19
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.20418635437318527, y: 0.24988894448726334, alpha: -0.028363061038925608}}
goal:  {mode: 2, pose: {x: 0.2997640487416983, y: -0.15907614145954385, alpha: 0.08184042964090321}}
