# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.154, min |det B|/eps_B 13.8.
name: m2-singular-11
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.5816869974623802, y: -0.029344320699367432, alpha: -0.744306497824097}}
goal:  {mode: 2, pose: {x: 0.26047929746947407, y: -0.28962881086572295, alpha: 2.2843892097118363}}
