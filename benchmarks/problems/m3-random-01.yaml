# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 20, min |det B|/eps_B 92.6.
name: m3-random-01
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.03737120684817516, y: 0.12369638630827995, alpha: 0.2913116119257574}}
goal:  {mode: 3, pose: {x: -0.03916237970327549, y: 0.1417708847801869, alpha: -0.2497888525950283}}
