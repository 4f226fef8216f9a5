# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: cross; mode 4 -> mode 3 through the home pose.
name: x43-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.20819254651047375, z: -0.15076032952924834, alpha: -0.6510846854118532}}
goal:  {mode: 3, pose: {x: -0.1853628012808311, y: -0.04647672381033874, alpha: 0.3152703730249763}}
