# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: singular; straight line in pose space: crosses det A = 0; min |det A|/eps_A 0.125, min |det B|/eps_B 22.1.
name: m2-singular-08
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 2, pose: {x: 0.346173227790715, y: -0.3024764701098289, alpha: -0.8875709689670064}}
goal:  {mode: 2, pose: {x: 0.5268040077361118, y: -0.19597354749472704, alpha: 2.468896227063526}}
