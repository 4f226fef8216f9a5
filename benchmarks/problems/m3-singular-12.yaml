# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.00778, min |det B|/eps_B 19.9.
name: m3-singular-12
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: 0.21454775983997476, y: 0.23528200963455104, alpha: 0.6590113797460746}}
goal:  {mode: 3, pose: {x: -0.5582276764997605, y: -0.23461986008658287, alpha: 0.37463927400878694}}
