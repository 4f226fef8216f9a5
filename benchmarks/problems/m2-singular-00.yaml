# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.0674, min |det B|/eps_B 42.5.
name: m2-singular-00
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.4297150594366077, y: 0.24846587594066383, alpha: 2.3613051593323666}}
goal:  {mode: 2, pose: {x: 0.017459884622087696, y: 0.045547280415078606, alpha: -1.0133618626717875}}
