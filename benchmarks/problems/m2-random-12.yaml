# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 29.9, min |det B|/eps_B 92.1.
name: m2-random-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: -0.0026224177288645123, y: 0.14481518986747383, alpha: 0.046172600946793985}}
goal:  {mode: 2, pose: {x: 0.07434707684115938, y: -0.2789452699637865, alpha: -0.6461024969219247}}
