# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 48.4, min |det B|/eps_B 77.
name: m2-random-22
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.1525240897549785, y: 0.24165967006371653, alpha: -0.32775837481638503}}
goal:  {mode: 2, pose: {x: 0.269143632316821, y: 0.21917395712757953, alpha: -0.4390593580655926}}
