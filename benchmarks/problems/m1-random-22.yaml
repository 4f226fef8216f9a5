# Comparison benchmark problem (benchmarks/compare/generator.py, seed 7).
# family: random; straight line in pose space: clear of det A = 0; min |det A|/eps_A 41, min |det B|/eps_B 56.6.
name: m1-random-22
working_mode: [1, 1, 1]
limits: {max_velocity: 1.0, max_acceleration: 5.0, max_jerk: 50.0}
transitions: {policy: home, dwell: 0.5}
objective: time
start: {mode: 1, pose: {x: 0.23684631418665336, y: -0.27096234965411414, z: -0.09050640120481096}}
goal:  {mode: 1, pose: {x: 0.05388335786978782, y: 0.2880410627650483, z: -0.1179507696330161}}
