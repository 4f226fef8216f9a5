# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 33.7, min |det B|/eps_B 84.2.
name: m3-random-07
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 3, pose: {x: -0.17164695552424603, y: -0.09513771490888132, alpha: -0.520108048838059}}
goal:  {mode: 3, pose: {x: 0.08186231771115893, y: 0.06849258548398474, alpha: 0.035552931850669545}}
