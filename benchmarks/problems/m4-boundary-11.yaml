# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 8.09, min |det B|/eps_B 4.87.
name: m4-boundary-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.1605039721621082, z: 0.9723694342549345, alpha: 0.3728403697191418}}
goal:  {mode: 4, pose: {y: -0.05434920640042895, z: 0.09330984941050358, alpha: 1.0507175386256429}}
