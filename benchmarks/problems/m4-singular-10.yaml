# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: grazes det A = 0 (below the margin); min |det A|/eps_A 0.322, min |det B|/eps_B 10.9.
name: m4-singular-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: -0.16872319819541926, z: 0.9290249681067904, alpha: 2.200729044198707}}
goal:  {mode: 4, pose: {y: 0.2806615106835282, z: 0.13272770225824848, alpha: 1.368366000935878}}
