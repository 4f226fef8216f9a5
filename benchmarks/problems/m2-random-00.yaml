# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 37, min |det B|/eps_B 84.2.
name: m2-random-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.20373518858404827, y: 0.23992503201523402, alpha: -0.24814286439479827}}
goal:  {mode: 2, pose: {x: 0.03243555806438808, y: 0.2872217451585252, alpha: 0.6547888451196395}}
