# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.011, min |det B|/eps_B 32.3.
name: m3-singular-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.047436945229779814, y: 0.049817600442982, alpha: 0.6828480800330827}}
goal:  {mode: 3, pose: {x: -0.5118703073687225, y: -0.2221218424098524, alpha: 0.42801415949938537}}
