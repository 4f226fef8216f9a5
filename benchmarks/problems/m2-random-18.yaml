# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 3.11, min |det B|/eps_B 85.2.
name: m2-random-18
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.19479244531799084, y: 0.20798269396484897, alpha: 0.912985770797992}}
goal:  {mode: 2, pose: {x: -0.03204733667583598, y: -0.017663179029856868, alpha: -0.4935633637408332}}
