# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 10.6, min |det B|/eps_B 91.7.
name: m3-random-04
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.004510707958776949, y: 0.04942342335206723, alpha: -0.0595715027656023}}
goal:  {mode: 3, pose: {x: -0.0024178178530070427, y: 0.020319607074894108, alpha: 0.44790565063162846}}
