# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 42.4, min |det B|/eps_B 4.91.
name: m3-boundary-10
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.5599166748178519, y: -0.14434777518815406, alpha: -0.7550072805338746}}
goal:  {mode: 3, pose: {x: 0.5192470582142314, y: -0.3634162522746654, alpha: -0.47440631225107}}
