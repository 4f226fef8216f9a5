# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 37.2, min |det B|/eps_B 67.3.
name: m1-random-09
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.24278977591134915, y: -0.17426480036479325, z: -0.053696953357655175}}
goal:  {mode: 1, pose: {x: 0.15283311241610792, y: -0.26407431860371183, z: 0.07613913282972962}}
