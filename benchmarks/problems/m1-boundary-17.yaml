# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: boundary; straight line in pose space: clear of det A = 0; min |det A|/eps_A 44.4, min |det B|/eps_B 4.61.
name: m1-boundary-17
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.791091016939534, y: -0.06764973473467278, z: 0.20582516281322039}}
goal:  {mode: 1, pose: {x: 0.5809088037082539, y: -0.2916043084412121, z: 0.2773421612843998}}
