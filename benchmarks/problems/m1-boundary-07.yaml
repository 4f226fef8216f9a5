# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 38.1, min |det B|/eps_B 5.33.
name: m1-boundary-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.15965100318658765, y: 0.2173548108554989, z: 0.9451017876770398}}
goal:  {mode: 1, pose: {x: -0.6300390201301929, y: 0.19093720573118123, z: 0.4031972404793247}}
