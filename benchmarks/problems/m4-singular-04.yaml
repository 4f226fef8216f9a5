# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00531, min |det B|/eps_B 9.04.
name: m4-singular-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 4, pose: {y: 0.18432374080276714, z: 0.9305874177087905, alpha: 2.401879470038205}}
goal:  {mode: 4, pose: {y: -0.05437294317068042, z: -0.018365461754321633, alpha: 1.4685183901401775}}
