# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 36.6, min |det B|/eps_B 4.69.
name: m1-boundary-13
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: -0.5569097682591075, y: -0.3510685162209901, z: -0.029330362826192724}}
goal:  {mode: 1, pose: {x: -0.16390033718828967, y: -0.15831902026869918, z: 0.1395434950546055}}
