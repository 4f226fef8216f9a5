# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 35, min |det B|/eps_B 4.6.
name: m1-boundary-03
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.4012908361703744, y: -0.01614046352196563, z: 0.5819006845491164}}
goal:  {mode: 1, pose: {x: 0.7868275345102114, y: 0.3876805606940742, z: 0.19745801479939673}}
