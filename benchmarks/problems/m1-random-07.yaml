# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 39, min |det B|/eps_B 74.1.
name: m1-random-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.24858401953763343, y: 0.2943027728690208, z: -0.008273281186248926}}
goal:  {mode: 1, pose: {x: -0.06015419835400926, y: -0.26320409303687575, z: -0.07591339976633771}}
